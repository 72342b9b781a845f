"""Polygons as GDS/DXF can hold them: no holes (keyhole outlines), at most MAX_POINTS vertices.

Keyholes are exact: each hole is joined to the outline by a zero-width bridge between two
existing vertices (the hole's and one of the outline's that sees it without crossing any edge),
so no vertex leaves the 1 nm grid and the area is unchanged. (gdstk.boolean's keyholes cut to
new, off-grid points on the outline, which the GDS grid then moves by up to 0.5 nm.)
An outline of more than max_points vertices is split the same way, along chords between two of
its own vertices; only where no such chord exists does gdstk.fracture cut it (at new points,
snapped to the grid, shared by the pieces on either side).
"""

from __future__ import annotations

import gdstk
import numpy as np

from memsyn_cli.layout.model import PolygonData

MAX_POINTS = 4000  # readers that take the GDS record length as signed break above 4095; 8190 is the hard limit
PRECISION_UM = 1e-4  # fracturing at 0.1 nm, then snapped to the 1 nm grid
GRID_DIGITS = 3


def _signed_area(r: np.ndarray) -> float:
    x, y = r[:, 0], r[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def keyhole(exterior: np.ndarray, holes) -> np.ndarray:
    """One hole-free ring of the polygon: every hole bridged to the outline vertex to vertex."""
    import shapely
    from shapely.geometry import LineString, MultiLineString

    outer = exterior if _signed_area(exterior) > 0 else exterior[::-1]
    pending = [h if _signed_area(h) < 0 else h[::-1] for h in holes]
    pending.sort(key=lambda h: -h[:, 0].max())  # rightmost first, as in ear-clipping hole elimination
    while pending:
        hole = pending.pop(0)
        rings = [outer, hole, *pending]
        walls = MultiLineString([np.vstack([r, r[:1]]) for r in rings])
        shapely.prepare(walls)
        m = int(np.argmax(hole[:, 0]))
        order = np.argsort(np.hypot(*(outer - hole[m]).T))
        for k in order:  # the nearest outline vertex whose bridge meets no edge on its way
            if _clear(LineString([outer[k], hole[m]]), walls):
                break
        else:  # no vertex sees it (cannot happen for a valid polygon): the nearest one
            k = int(order[0])
        h = np.roll(hole, -m, axis=0)
        outer = np.vstack([outer[: k + 1], h, h[:1], outer[k: k + 1], outer[k + 1:]])
    return outer


def _clear(seg, walls) -> bool:
    """The open segment meets no wall: it touches them only at its two end points."""
    import shapely

    inter = seg.intersection(walls)
    if inter.is_empty:
        return True
    if inter.geom_type not in ("Point", "MultiPoint"):
        return False
    ends = {tuple(c) for c in np.asarray(seg.coords)}
    return {tuple(c) for c in shapely.get_coordinates(inter)} <= ends


def split(ring: np.ndarray, max_points: int) -> list[np.ndarray]:
    """A ring of more than max_points vertices cut along chords between its own vertices (exact:
    no new vertex, the pieces tile the polygon), recursively; gdstk.fracture where no chord is found."""
    import shapely
    from shapely.geometry import LineString, MultiLineString, Point, Polygon

    if len(ring) <= max_points:
        return [ring]
    n = len(ring)
    walls = MultiLineString([np.vstack([ring, ring[:1]])])
    shapely.prepare(walls)
    area = Polygon(ring)
    for i in np.linspace(0, n, 16, endpoint=False).astype(int):
        window = (i + np.arange(n // 4, 3 * n // 4 + 1)) % n  # both pieces keep at least a quarter
        near = window[np.argsort(np.hypot(*(ring[window] - ring[i]).T))[:24]]
        for j in near:
            seg = LineString([ring[i], ring[j]])
            if seg.length > 0 and _clear(seg, walls) and area.contains(Point(seg.interpolate(0.5, normalized=True))):
                a, b = sorted((int(i), int(j)))
                return split(ring[a: b + 1], max_points) + split(np.vstack([ring[b:], ring[: a + 1]]), max_points)
    pieces = gdstk.Polygon(ring).fracture(max_points=max_points, precision=PRECISION_UM)
    return [np.round(q.points, GRID_DIGITS) for q in pieces]


def outlines(p: PolygonData, max_points: int = MAX_POINTS) -> list[np.ndarray]:
    """Hole-free outlines of one polygon: holes become keyholes, and an outline of more than
    max_points vertices is split into pieces that union back to it."""
    if not p.holes and len(p.exterior) <= max_points:
        return [p.exterior]  # the common case: the array itself, no copy
    ring = keyhole(p.exterior, p.holes) if p.holes else p.exterior
    return split(ring, max_points)
