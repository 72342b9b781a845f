"""SOI release: the HF etch undercuts the buried oxide by u from every silicon edge.

- released silicon (every link but the anchor, every beam) must come free: eroded by u it vanishes;
  bodies wider than 2u get a pattern of square release holes (side and pitch from the process: the
  web between holes at most √2·u), kept out of the hinges and the conjugate profiles;
- an anchor must survive: eroded by u it still holds a disc `anchor_margin_um` across.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from memsyn_cli.checks import Check, check


def holes(body, keep_out, hole: float, pitch: float, edge: float) -> list[Polygon]:
    """Square holes on a grid of `pitch`, each at least `edge` (a minimum line) inside the body and
    outside `keep_out`; on the 1 nm grid."""
    if body.is_empty:
        return []
    room = body.buffer(-(edge + hole / 2 * math.sqrt(2)), quad_segs=4)
    if not keep_out.is_empty:
        room = room.difference(keep_out.buffer(edge + hole / 2 * math.sqrt(2), quad_segs=4))
    if room.is_empty:
        return []
    x0, y0, x1, y1 = room.bounds
    # rows spread evenly from one side of the room to the other, at most a pitch apart
    xs = np.linspace(x0, x1, max(2, math.ceil((x1 - x0) / pitch) + 1))
    ys = np.linspace(y0, y1, max(2, math.ceil((y1 - y0) / pitch) + 1))
    X, Y = np.meshgrid(xs, ys)
    pts = shapely.points(X.ravel(), Y.ravel())
    inside = shapely.intersects(room, pts)
    h = hole / 2
    c = np.round(np.c_[X.ravel()[inside], Y.ravel()[inside]], 3)
    return list(shapely.box(c[:, 0] - h, c[:, 1] - h, c[:, 0] + h, c[:, 1] + h))


def free(geom, u: float) -> bool:
    """Eroded by the undercut it vanishes (the oxide under it is gone)."""
    return shapely.buffer(geom, -u * (1 - 1e-6), quad_segs=8).is_empty


def survives(geom, u: float, margin: float) -> bool:
    """Eroded by the undercut it still holds a disc `margin` across."""
    return not shapely.buffer(geom, -(u + margin / 2), quad_segs=8).is_empty


def checks(released: dict[str, Polygon], anchors: dict[str, Polygon], process) -> list[Check]:
    u, m = process.undercut_um, process.anchor_margin_um
    stuck = [n for n, g in released.items() if not free(g, u)]
    weak = [n for n, g in anchors.items() if not survives(g, u, m)]
    return [check("release-free", not stuck, f"not free after the {u:g} µm undercut: {', '.join(stuck)} "
                  "(wider than 2u without release holes)" if stuck else
                  f"every released part comes free in the {u:g} µm HF undercut"),
            check("anchor-survives", not weak, f"anchors lost to the {u:g} µm undercut (they keep less than "
                  f"{m:g} µm of oxide across): {', '.join(weak)}" if weak else
                  f"every anchor keeps at least {m:g} µm of oxide after the {u:g} µm undercut")]


def plate(size: float, process, edge: float) -> tuple[Polygon, list[Polygon]]:
    """A released square plate `size` across with its holes (the benchmark's 1 × 1 mm plate)."""
    p = box(0, 0, size, size)
    hs = holes(p, Polygon(), process.hole_um, process.hole_pitch_um, edge)
    return p, hs


def perforate(body, keep_out, process, edge: float) -> tuple[Polygon, list[Polygon]]:
    """The body with release holes where it would not come free: square holes (side `hole_um`) at
    least `edge` (the minimum line) inside it, out of `keep_out` (hinges, profiles, pad roots), at
    least `edge` apart, placed greedily over the parts that survive the undercut."""
    u, h = process.undercut_um, process.hole_um
    stuck = shapely.buffer(body, -u * (1 - 1e-6), quad_segs=8)
    if stuck.is_empty:
        return body, []
    room = body.buffer(-(edge + h / math.sqrt(2)), quad_segs=4)
    if not keep_out.is_empty:
        room = room.difference(keep_out)
    room = room.intersection(stuck.buffer(u + h, quad_segs=4))
    if room.is_empty:
        return body, []
    step = h / 3
    x0, y0, x1, y1 = room.bounds
    X, Y = np.meshgrid(np.arange(x0, x1 + step, step), np.arange(y0, y1 + step, step))
    shapely.prepare(room)  # (a prepared polygon answers each point in log time)
    inside = shapely.intersects_xy(room, X.ravel(), Y.ravel())
    pts = np.c_[X.ravel()[inside], Y.ravel()[inside]]
    # greedy, farthest from the body's edges first: centres at least h + edge apart (Chebyshev)
    depth = _distance_to(body.exterior, pts)
    chosen: list[np.ndarray] = []
    sep = h + edge
    grid: dict[tuple[int, int], list[np.ndarray]] = {}
    for k in np.argsort(-depth, kind="stable"):
        p = pts[k]
        cx, cy = int(p[0] // sep), int(p[1] // sep)
        near = [q for i in (-1, 0, 1) for j in (-1, 0, 1) for q in grid.get((cx + i, cy + j), [])]
        if all(max(abs(p[0] - q[0]), abs(p[1] - q[1])) >= sep for q in near):
            chosen.append(p)
            grid.setdefault((cx, cy), []).append(p)
    c = np.round(np.asarray(chosen), 3).reshape(-1, 2)
    hs = list(shapely.box(c[:, 0] - h / 2, c[:, 1] - h / 2, c[:, 0] + h / 2, c[:, 1] + h / 2))
    return (body.difference(shapely.union_all(hs)) if hs else body), hs


def _distance_to(line, pts: np.ndarray) -> np.ndarray:
    """Each point's distance to a line (its nearest segment, found in an STRtree of the segments)."""
    if not len(pts):
        return np.zeros(0)
    xy = np.asarray(line.coords)
    tree = shapely.STRtree(shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1)))
    (i, _), d = tree.query_nearest(shapely.points(pts), return_distance=True, all_matches=False)
    out = np.empty(len(pts))
    out[i] = d
    return out


def anchor_block(ground, others, process, trench: float, tol: float):
    """The ground link widened into an anchor that survives the undercut: a disc of radius
    u + margin/2 (and a hair) where the ground link is farthest from everything else, kept
    two trenches from every other part."""
    from memsyn_cli.hinges import geometry

    u, m = process.undercut_um, process.anchor_margin_um
    radius = (u + m / 2) * 1.05 + 2 * tol
    x0, y0, x1, y1 = ground.bounds
    step = max(1.0, min(x1 - x0, y1 - y0, 4 * radius) / 8)
    X, Y = np.meshgrid(np.arange(x0, x1 + step, step), np.arange(y0, y1 + step, step))
    pts = shapely.points(X.ravel(), Y.ravel())
    pts = pts[shapely.intersects(ground, pts)]
    if not len(pts):
        return ground
    best = pts[int(np.argmax(shapely.distance(others, pts)))] if not others.is_empty else pts[0]
    block = geometry.disc((best.x, best.y), radius, tol)
    if not others.is_empty:
        block = block.difference(geometry.grow(others, 2 * trench, tol))
    return shapely.union_all([ground, block])


SLIVER_UM2 = 0.01  # oxide left beyond an anchor smaller than this is numerical (buffer arcs), not a holder


def _radius(geom) -> float:
    """The radius of the largest disc inside a geometry (its pole of inaccessibility; 0 for an empty one)."""
    parts = [g for g in shapely.get_parts(geom) if not g.is_empty and g.area > 0]
    return max((shapely.length(shapely.maximum_inscribed_circle(g, 1e-3)) for g in parts), default=0.0)


def _window(si, stuck_oxide, anchors, u: float, m: float) -> str:
    """What undercut would release the written polygons: the oxide left beyond the anchors vanishes once the
    undercut reaches u + the radius of its largest inscribed disc (the farthest released silicon from an edge);
    the anchors keep m of oxide up to their own largest inscribed disc less m/2. Issue 22 item 7."""
    need = u + _radius(stuck_oxide)
    keep = min((_radius(si.intersection(a)) for a in anchors), default=0.0) - m / 2
    if need <= keep:
        return (f". The written polygons release at an undercut of {need:.2f} µm (process.undercut_um from {need:.2f} "
                f"to {keep:.2f} µm keeps every anchor {m:g} µm of oxide)")
    return (f". They release only at an undercut of {need:.2f} µm, where the anchors keep less than {m:g} µm of oxide "
            f"(they keep it up to {max(keep, 0.0):.2f} µm): more release holes, or larger anchors")


def written_checks(layers: dict, process, silicon=None) -> list[Check]:
    """The release checks on the polygons as written (`layers` as memsyn_cli.layout.drc.check takes
    them: {name: [(exterior, holes, tag)]}, from the layout or read back from a GDS): the silicon
    (device ∪ anchor, merged, release holes included) eroded by the undercut u is the oxide left
    under it. That oxide must lie under the anchors (oxide beyond them holds released silicon to the
    handle wafer, even where it runs on from an anchor's oxide), and every anchor must keep oxide `anchor_margin_um` across (the
    silicon eroded by u + margin/2 still reaches into it). `silicon`: those layers' merged bodies when
    the DRC has merged them already (its Report.silicon: one merge for both), else merged here."""
    from memsyn_cli.layout.drc import SILICON, merge

    def polys(names):
        return [Polygon(e, h) for n in names for e, h, _ in layers.get(n, []) if len(e) >= 3]

    u, m = process.undercut_um, process.anchor_margin_um
    bodies = merge([shapely.make_valid(p) for p in polys(SILICON)]) if silicon is None else list(silicon)
    si = shapely.union_all(bodies)
    anchors = merge([shapely.make_valid(p) for p in polys(["anchor"])])
    held = shapely.union_all(anchors) if anchors else Polygon()
    oxide = shapely.buffer(si, -u * (1 - 1e-6), quad_segs=8)
    tagged = [(t, Polygon(e, h)) for e, h, t in layers.get("device", []) if t and len(e) >= 3]
    stuck = []
    for piece in shapely.get_parts(oxide.difference(held)):  # oxide beyond the anchors: it holds released silicon
        if piece.is_empty or piece.area < SLIVER_UM2:
            continue
        names = sorted({t[5:] for t, p in tagged if t.startswith("link:") and p.intersects(piece)})
        c = piece.representative_point()
        stuck.append(f"{'/'.join(names) or 'silicon'} at ({c.x:.1f}, {c.y:.1f}) µm, {piece.area:.0f} µm² of oxide")
    kept = shapely.buffer(si, -(u + m / 2), quad_segs=8)
    advice = _window(si, oxide.difference(held), anchors, u, m) if stuck else ""
    weak = []
    for a in anchors:
        if kept.intersection(a).is_empty:
            c = a.representative_point()
            weak.append(f"anchor at ({c.x:.1f}, {c.y:.1f}) µm")
    if not anchors:
        weak.append("no polygon on the anchor layer")
    return [check("release-free", not stuck, f"not free after the {u:g} µm HF undercut, judged on the written "
                  f"polygons: {'; '.join(stuck[:5])}" + (f"; and {len(stuck) - 5} more" if len(stuck) > 5 else "")
                  + advice if stuck else f"every released part comes free in the {u:g} µm HF undercut (the written polygons: "
                  f"the oxide left lies under the {len(anchors)} anchor(s) only)"),
            check("anchor-survives", not weak, f"anchors lost to the {u:g} µm undercut (less than {m:g} µm of oxide "
                  f"across): {'; '.join(weak)}" if weak else
                  f"every anchor keeps at least {m:g} µm of oxide after the {u:g} µm undercut (the written polygons)")]
