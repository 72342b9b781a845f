"""preview.png: the drawn device with its PRB linkage over it; the other configurations faint (the
PRB linkage in blue, the rigid links as grey outlines); a close-up of the hinge that turns most."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _prb_lines(ax, prb, conf, **kw):
    for name, link in prb.links.items():
        nodes = link.joints + link.points
        pts = np.array([conf[n] for n in nodes])
        if len(pts) < 2:
            continue
        if len(pts) > 2:
            hub = pts[: len(link.joints)].mean(0) if len(link.joints) > 1 else pts[0]
            segs = [(pts[i], pts[i + 1]) for i in range(len(link.joints) - 1)] + [(hub, p) for p in pts[len(link.joints):]]
        else:
            segs = [(pts[0], pts[1])]
        style = dict(kw)
        if link.virtual:
            style.update(ls=":", lw=0.8)
        for a, b in segs:
            ax.plot([a[0], b[0]], [a[1], b[1]], **style)


def draw(design, path: Path) -> None:
    from memsyn_cli.export.figure import figure

    zoom = max(design.hinges, key=lambda h: h.required_range_deg, default=None)
    if zoom is not None:
        fig = figure(figsize=(12, 6), dpi=110)
        (ax, az) = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.6, 1]})
    else:
        fig = figure(figsize=(8, 7), dpi=110)
        ax = fig.subplots()
        az = None
    prb = design.prb.scaled(design.scale) if design.prb is not None else None
    for a in [ax] + ([az] if az is not None else []):
        _draw_on(a, design, prb)
    if az is not None:
        r = zoom.beam.radius_um + zoom.beam.width_um + zoom.gap_um + 2 * zoom.pad_width_um
        cx, cy = zoom.beam.center_um  # the arc's centre: the whole hinge is in view
        az.set_xlim(cx - r, cx + r)
        az.set_ylim(cy - r, cy + r)
        margin = design.spec.get("hinges", {}).get("range_margin", 1.0)
        az.set_title(f"hinge {zoom.joint}: R {zoom.beam.radius_um:.1f} µm, w {zoom.beam.width_um:.1f} µm\nneeds "
                     f"±{zoom.required_range_deg:.1f}° (motion × {margin:g}), allows ±{zoom.allowable_range_deg:.1f}°",
                     fontsize=9)
        az.set_aspect("equal")
        az.set_xlabel("x (µm)")
    failed = [c for c in design.checks if not c.passed]
    status = "all checks passed" if not failed else f"{len(failed)} of {len(design.checks)} checks FAILED"
    scaled = f" (motion scaled ×{design.scale:g})" if design.motion_scaled else ""
    ax.set_title(f"{design.name}: {design.kinematics.get('method', '')}, scale {design.scale:g}{scaled} — {status}",
                 fontsize=10)
    if design.layout is None and design.prb is not None:
        ax.text(0.02, 0.02, "mask not drawn: " + "; ".join(f"{c.name}: {c.detail}" for c in failed)[:300],
                transform=ax.transAxes, fontsize=7, color="#b00", wrap=True, va="bottom")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.05)
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    fig.tight_layout()
    fig.savefig(path)


def _draw_on(ax, design, prb) -> None:
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MPath

    if design.layout is not None:
        colours = {"link": "#c9ced6", "beam": "#d62728", "point": "#2ca02c"}
        ground = {f"link:{n}" for n, l in prb.links.items() if l.ground} if prb else set()
        for lname, layer in design.layout.layers.items():
            if lname not in ("device", "marker"):
                continue
            for p in layer.polygons:
                kind = p.tag.split(":")[0]
                verts, codes = [], []
                for ring in [p.exterior] + p.holes:
                    r = np.asarray(ring)
                    verts += list(r) + [r[0]]
                    codes += [MPath.MOVETO] + [MPath.LINETO] * (len(r) - 1) + [MPath.CLOSEPOLY]
                face = "#8a94a6" if p.tag in ground else colours.get(kind, "#c9ced6")
                ax.add_patch(PathPatch(MPath(verts, codes), fc=face, ec="#333333", lw=0.4,
                                       hatch="//" if p.tag in ground else None, zorder=1))
        if prb is not None and prb.configurations:
            _moved_outlines(ax, design, prb)
    elif design.hinges:
        for h in design.hinges:  # the hinges as they would be, though they do not fit
            b = h.beam
            t = np.radians(np.linspace(b.start_deg, b.start_deg + b.sweep_deg, 100))
            ax.plot(b.center_um[0] + b.radius_um * np.cos(t), b.center_um[1] + b.radius_um * np.sin(t),
                    color="#d62728", lw=1, alpha=0.7)
    if prb is not None:
        for k, conf in enumerate(prb.configurations):
            if k != prb.reference:
                _prb_lines(ax, prb, conf, color="#1f77b4", lw=0.8, alpha=0.35, zorder=2)
        ref = prb.configurations[prb.reference] if prb.configurations else {
            **{j: v.xy_um for j, v in prb.joints.items()}, **prb.points_um}
        _prb_lines(ax, prb, ref, color="#1f77b4", lw=1.6, zorder=3)
        for j, v in prb.joints.items():
            ax.plot(*v.xy_um, "o", ms=5, mfc="white", mec="#1f77b4", zorder=4)
            ax.annotate(j, v.xy_um, xytext=(4, 4), textcoords="offset points", fontsize=8, color="#1f4e79")
        for n, xy in prb.points_um.items():
            ax.plot(*xy, "*", ms=10, color="#2ca02c", zorder=5)
            ax.annotate(n, xy, xytext=(5, -10), textcoords="offset points", fontsize=9, color="#2ca02c")
    ax.grid(True, lw=0.3, alpha=0.5)


def _moved_outlines(ax, design, prb) -> None:
    """The rigid links at the first and last configurations, as faint outlines: the device moving."""
    from memsyn_cli.layout.build import rigid_motion

    ends = {0, len(prb.configurations) - 1} - {prb.reference}
    for p in design.layout.layers["device"].polygons:
        if not p.tag.startswith("link:"):
            continue
        link = p.tag[5:]
        xy = np.asarray(p.exterior + p.exterior[:1])
        for k in ends:
            rot, origin, shift = rigid_motion(prb, link, prb.configurations[k])
            if rot == 0.0 and shift == (0.0, 0.0):
                continue
            c, s = np.cos(rot), np.sin(rot)
            d = xy - origin
            moved = np.c_[c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]] + origin + shift
            ax.plot(moved[:, 0], moved[:, 1], color="#555555", lw=0.4, alpha=0.45, zorder=0.5)
