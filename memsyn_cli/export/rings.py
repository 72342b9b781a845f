"""Polygons as GDS/DXF can hold them: no holes (keyhole outlines), at most MAX_POINTS vertices."""

from __future__ import annotations

import gdstk
import numpy as np

from memsyn_cli.layout.model import PolygonData

MAX_POINTS = 4000  # readers that take the GDS record length as signed break above 4095; 8190 is the hard limit
PRECISION_UM = 1e-3  # booleans and fracturing on the 1 nm grid


def outlines(p: PolygonData, max_points: int = MAX_POINTS) -> list[np.ndarray]:
    """Hole-free outlines of one polygon: holes become keyholes (gdstk.boolean), and an outline
    of more than max_points vertices is fractured into pieces that union back to it."""
    if not p.holes and len(p.exterior) <= max_points:
        return [p.exterior]  # the common case: the array itself, no copy
    outer = gdstk.Polygon(p.exterior)
    if p.holes:
        polys = gdstk.boolean(outer, [gdstk.Polygon(h) for h in p.holes], "not", precision=PRECISION_UM)
    else:
        polys = [outer]
    out = []
    for poly in polys:
        pieces = poly.fracture(max_points=max_points, precision=PRECISION_UM) if len(poly.points) > max_points else [poly]
        out += [np.asarray(q.points) for q in pieces]
    return out
