"""The printing layer: what the etch removes.

    etch = ((device ∪ anchor) ⊕ (trench + tol)) − (device ∪ anchor)   the trench band
           ∪ the parts of enclosed field islands too narrow to keep    (slivers, loose parts)
           ∪ release holes ∪ printed text and marks

A band of the minimum trench around every silicon polygon, not the whole die minus the silicon:
deep reactive-ion etching is aspect-ratio dependent (narrow trenches etch slower than open
fields, so a mask of uniform trenches etches through evenly and finishes at the same time),
open areas load the plasma and notch at the buried oxide of SOI, and the unetched field keeps
the device layer stiff and flat around the device. The field left between bands stays — except
the parts of an island enclosed by the band that would not survive on their own: narrower than
the minimum line (slivers) or, on SOI, than twice the HF undercut (they would be released and
float into the mechanism). Those parts (the island less its morphological opening by that
half-width) are etched away too.

The band is drawn by `shapely.buffer` with arcs whose chords lie inside the circle; it is made
`tol` wider so that the chords never bring a trench below its nominal width (DESIGN.md §5).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

GRID_DIGITS = 3  # 1 nm


def silicon(layout, names=("device", "anchor")):
    """Union of the silicon layers as one shapely geometry."""
    polys = [Polygon(p.exterior, p.holes) for n in names if n in layout.layers for p in layout.layers[n].polygons]
    return shapely.union_all(polys) if polys else Polygon()


def quad_segs(radius: float, tol: float) -> int:
    """Segments per quarter circle for a chord deviation of at most tol."""
    if radius <= tol:
        return 2
    return max(2, math.ceil((math.pi / 2) / (2 * math.acos(1 - tol / radius))))


def band(si, trench: float, tol: float):
    """The silicon with its trench band: si dilated by trench + tol (every chord outside the nominal width)."""
    d = trench + tol
    return si.buffer(d, quad_segs=quad_segs(d, tol))


def etch_region(layout, trench: float, tol: float, keep_r: float, extra=()):
    """The etched region (a shapely geometry): trench band, small enclosed islands, release holes, extras."""
    si = silicon(layout)
    if si.is_empty:
        return Polygon()
    grown = band(si, trench, tol)
    parts = [grown.difference(si)]
    for poly in getattr(grown, "geoms", [grown]):
        for hole in poly.interiors:  # field enclosed by the band: keep it only if it can stand on its own
            for island in polygons(Polygon(hole).difference(grown)):
                kept = island.buffer(-keep_r).buffer(keep_r, quad_segs=quad_segs(keep_r, tol))  # its wide parts
                parts.append(island.difference(kept))
    if "release" in layout.layers:
        parts += [Polygon(p.exterior, p.holes) for p in layout.layers["release"].polygons]
    parts += list(extra)
    return shapely.make_valid(shapely.union_all(parts))


def polygons(geom) -> list[Polygon]:
    """The polygons of a geometry, in a stable order (by their lowest-left vertex)."""
    if geom.is_empty:
        return []
    if isinstance(geom, Polygon):
        out = [geom]
    elif isinstance(geom, MultiPolygon):
        out = list(geom.geoms)
    else:  # a GeometryCollection from make_valid: keep the areas
        out = [g for part in getattr(geom, "geoms", []) for g in polygons(part)]
    out = [p for p in out if p.area > 0]
    return sorted(out, key=lambda p: (round(p.bounds[1], 6), round(p.bounds[0], 6)))


def snapped(ring_coords) -> np.ndarray:
    """A shapely ring on the 1 nm grid, without the repeated closing vertex."""
    return np.round(np.asarray(ring_coords)[:-1], GRID_DIGITS)
