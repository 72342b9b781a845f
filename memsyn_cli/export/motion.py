"""motion.gif: the drawn device and its PRB linkage through the motion, with the traced curve of every
named point (the coupler curve: B of a Burmester design, P of guidance, M of the platform; the
coupler's midpoint for a function generator) and the precision configurations marked.

Drawn with Pillow directly (no matplotlib per frame): each rigid body is its layout polygon moved
with its PRB link (layout.build.rigid_motion), the linkage is lines between the joints, so a frame
costs a few polygon fills and the whole animation a fraction of a second.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

SIZE = 440  # px, square
FRAMES = 24  # forward; the animation plays forward and back
# a fixed palette: frames are drawn as palette images, so writing the GIF needs no colour quantisation
PALETTE = [(255, 255, 255), (201, 206, 214), (138, 148, 166), (31, 119, 180), (31, 78, 121), (44, 160, 44),
           (214, 39, 40), (40, 40, 40), (80, 80, 80)]
BG, LINK, GROUND, PRB, JOINT, CURVE, PREC, TEXT, EDGE = range(len(PALETTE))


def _frames_confs(prb) -> list[dict]:
    motion = prb.motion or prb.configurations
    idx = np.unique(np.linspace(0, len(motion) - 1, min(FRAMES, len(motion))).round().astype(int))
    return [motion[i] for i in idx]


def _traced(prb) -> dict[str, np.ndarray]:
    """The curve of each named point over the motion; a function generator's coupler midpoint otherwise."""
    motion = prb.motion or prb.configurations
    names = [n for n in prb.points_um if all(n in c for c in motion)]
    if names:
        return {n: np.array([c[n] for c in motion], float) for n in names}
    coupler = prb.links.get("coupler")  # the four-bar's names (topology.graph.fourbar)
    if coupler is None or len(coupler.joints) != 2:
        return {}
    a, b = coupler.joints
    return {"coupler midpoint": np.array([(np.asarray(c[a]) + np.asarray(c[b])) / 2 for c in motion], float)}


def frames(design) -> list:
    """The animation's frames as Pillow images (forward only)."""
    from PIL import Image, ImageDraw, ImageFont

    from memsyn_cli.layout.build import rigid_motion

    prb = design.prb.scaled(design.scale)
    confs = _frames_confs(prb)
    bodies = []
    if design.layout is not None:
        ground = {f"link:{n}" for n, l in prb.links.items() if l.ground}
        for p in design.layout.layers["device"].polygons:
            if p.tag.startswith("link:"):
                bodies.append((p.tag[5:], np.asarray(p.exterior, float), p.tag in ground))
    curves = _traced(prb)
    prec = [np.array([c[n] for c in prb.configurations], float) for n in curves if n in prb.points_um] or \
        [np.array([list(c.values()) for c in prb.configurations], float).reshape(-1, 2)]
    every = [b[1] for b in bodies] + [np.array(list(c.values()), float) for c in confs] + list(curves.values())
    allp = np.vstack([np.asarray(e, float).reshape(-1, 2) for e in every])
    lo, hi = allp.min(0), allp.max(0)
    span = float((hi - lo).max()) or 1.0
    s = (SIZE - 40) / span
    off = np.array([SIZE / 2, SIZE / 2]) - s * (lo + hi) / 2

    def px(xy):
        q = np.asarray(xy, float).reshape(-1, 2) * s + off
        q[:, 1] = SIZE - q[:, 1]  # y up
        return q.ravel().tolist()

    font = ImageFont.load_default_imagefont()  # the bitmap font: rendering text is most of a frame otherwise
    out = []
    for k, conf in enumerate(confs):
        im = Image.new("P", (SIZE, SIZE), BG)
        im.putpalette([v for rgb in PALETTE for v in rgb])
        dr = ImageDraw.Draw(im)
        for link, ring, is_ground in bodies:
            rot, origin, shift = rigid_motion(prb, link, conf)
            c, sn = np.cos(rot), np.sin(rot)
            d = ring - origin
            moved = np.c_[c * d[:, 0] - sn * d[:, 1], sn * d[:, 0] + c * d[:, 1]] + origin + shift
            dr.polygon(px(moved), fill=GROUND if is_ground else LINK, outline=EDGE)
        for name, curve in curves.items():
            dr.line(px(curve), fill=CURVE, width=1)
        for pts in prec:
            q = px(pts)
            for x, y in zip(q[::2], q[1::2]):
                dr.ellipse([x - 3, y - 3, x + 3, y + 3], outline=PREC, width=2)
        for link in prb.links.values():
            nodes = [n for n in link.joints + link.points if n in conf]
            if len(nodes) >= 2 and not link.virtual:
                dr.line(px([conf[n] for n in nodes] + ([conf[nodes[0]]] if len(nodes) > 2 else [])), fill=PRB, width=2)
        for j in prb.joints:
            x, y = px(conf[j])
            dr.ellipse([x - 3, y - 3, x + 3, y + 3], fill=BG, outline=JOINT, width=2)
            dr.text((x + 4, y - 12), j, fill=JOINT, font=font)
        for n in curves:
            if n in conf:
                x, y = px(conf[n])
                dr.rectangle([x - 3, y - 3, x + 3, y + 3], fill=CURVE)
        dr.text((6, 6), f"{design.name}: frame {k + 1}/{len(confs)}, scale {design.scale:g}", fill=TEXT, font=font)
        dr.text((6, SIZE - 16), "grey device  blue PRB linkage  green traced curve  red precision",
                fill=TEXT, font=font)
        out.append(im)
    return out


def gif_bytes(design) -> bytes:
    ims = frames(design)
    seq = ims + ims[-2:0:-1]  # forward and back: the motion is a swing between its ends
    buf = io.BytesIO()
    seq[0].save(buf, format="GIF", save_all=True, append_images=seq[1:], duration=70, loop=0, optimize=False)
    return buf.getvalue()


def write(design, path: Path) -> None:
    Path(path).write_bytes(gif_bytes(design))
