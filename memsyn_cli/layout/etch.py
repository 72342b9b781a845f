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


# ------------------------------------------------------------------ etch bias (docs/etch.md)
#
# The etch takes `bias` from every silicon edge sideways; an edge facing a gap narrower than `gap_below` on the mask
# loses only `bias_gap` (less etchant reaches a narrow gap: the Berkeley SOI process of ProcessSpec's ETCH_BIAS).
#   etched(mask) = mask − (wide trench ⊕ bias) − (narrow trench ⊕ bias_gap)
# which for one bias everywhere is the erosion mask ⊖ bias, exactly. `compensate` is its inverse on the designed
# (etched, nominal) silicon D: every edge moved out by its bias (each parallel to itself, as the etch moves it;
# convex corners rounded, which the etch's erosion makes sharp again), so that etched(compensate(D)) = D.

def _grown(geom, d: float, tol: float = 1e-3):
    """geom with every edge moved out (d > 0) or in (d < 0) by |d|, each parallel to itself: the gentle corners of
    polygonised arcs mitred (no nanometre edges inserted, which a fab's edge-pair DRC would pair with anything),
    sharp convex corners bevelled inside the Minkowski disc, so that the union of grown pieces is the grown
    union but at those corners (the tagged pieces of a layout may each be grown)."""
    if d == 0:
        return geom
    return geom.buffer(d, join_style="mitre", mitre_limit=1.05)


def _narrow(trench, below: float, tol: float, corners: bool = True):
    """The parts of a trench region narrower than `below`: what a disc of that diameter does not reach, less
    (`corners`) the corners of wide openings (a disc leaves the wedge of a 90° corner unreached, r (√2 − 1)
    deep: no narrow gap, which the etch model must not take for one; the compensation may, so that a narrow gap
    keeps its gap bias right up to where it opens)."""
    if below <= 0 or trench.is_empty:
        return Polygon()
    r = below / 2
    q = quad_segs(r, tol)
    wide = trench.buffer(-r, quad_segs=q).buffer(r, quad_segs=q)
    if corners:
        wide = wide.buffer(r * (math.sqrt(2) - 1) * 1.01, quad_segs=q)
    return shapely.make_valid(trench.difference(wide))


def _in(geom, d: float):
    """geom with every edge moved in by d, parallel to itself, corners kept sharp (mitred): the edge-pair
    metric of the device rules then sees the etched edges, not the roundings of a buffer's corners."""
    return geom.buffer(-d, join_style="mitre", mitre_limit=10.0)


def etched(si, bias: float, bias_gap: float | None = None, gap_below: float = 0.0, tol: float = 1e-3):
    """The silicon left after the etch of mask silicon `si` (a shapely geometry): every edge in by `bias`, an
    edge facing a mask gap under `gap_below` by `bias_gap`; each edge parallel to itself (corners mitred). A
    negative bias (a low corner past zero) grows the silicon uniformly."""
    if si.is_empty:
        return si
    if bias_gap is None or bias_gap == bias or gap_below <= 0 or min(bias, bias_gap) < 0:
        return shapely.make_valid(_in(si, bias))
    field = shapely.box(*si.buffer(gap_below + bias + 1.0).bounds).difference(si)
    narrow = _narrow(field, gap_below, tol)
    wide = field.difference(narrow)
    out = si.difference(_in(wide, -bias))
    if not narrow.is_empty and bias_gap > 0:
        out = out.difference(_in(narrow, -bias_gap))
    return shapely.make_valid(out)


def compensate(design, bias: float, bias_gap: float | None = None, gap_below: float = 0.0):
    """The mask silicon that etches to the designed silicon `design`: every edge out by its bias.
    With a gap bias, the edges of a designed gap that is narrow on the mask (designed gap − 2 bias_gap <
    gap_below) move out by bias_gap only. Exact (etched(compensate(D)) = D) but at concave corners sharper than
    the bias (the etch rounds them with its own radius): memsyn's have fillets wider than any bias."""
    if design.is_empty or bias == 0 and not bias_gap:
        return design
    grown = _grown(design, bias)
    if bias_gap is None or bias_gap == bias or gap_below <= 0:
        return shapely.make_valid(grown)
    field = shapely.box(*design.buffer(gap_below + 2 * bias + 1.0).bounds).difference(design)
    narrow = _narrow(field, gap_below + 2 * bias_gap, 1e-3, corners=False)  # narrow on the mask: designed − 2 bias_gap
    return shapely.make_valid(shapely.union_all([grown.difference(narrow), _grown(design, bias_gap)]))


COMPENSATED = ("device",)  # the silicon drawn wider by the bias (release holes narrower); the anchor layer marks
# what the fab holds, inside the device: it keeps its clearance from the beams as designed


HAIR_UM = 5e-3  # each piece reaches this much past the whole it is cut from: past the tidy's 1.5 nm and a rounding


def compensate_layout(layout, process, written_parts):
    """The layout's silicon as the mask draws it: every edge out by the process's edge bias (`compensate`,
    polygon by polygon: a union of edges moved out is the union moved out, so the tags stay), release holes
    narrowed alike. One bias for every edge: the etch band gives each edge a trench of the band's width to face
    (ProcessSpec.edge_bias_um). `written_parts(whole, [(geom, tag)])`: the tagged pieces of a geometry on the
    grid, their merge the whole's own outline (memsyn_cli.layout.build.written_parts); with no bias the pieces
    are rewritten so too."""
    b = process.edge_bias_um
    layers = dict(layout.layers)
    for name in (*COMPENSATED, "release"):
        if name not in layers:
            continue
        sign = -1.0 if name == "release" else 1.0
        polys = [Polygon(p.exterior, p.holes) for p in layers[name].polygons]
        # each piece grown a hair more and cut from the grown whole: the outline every piece shows is the whole's
        # own (same vertices in every piece), so a fab's merge on its grid leaves no nanometre jogs where two
        # pieces ran along one edge (a beam and its root stub) or one left it (a beam its root fillet), and the
        # union of the pieces is the grown whole
        parts = [(_grown(g, sign * b + HAIR_UM), p.tag) for p, g in zip(layers[name].polygons, polys)]
        out = written_parts(_grown(shapely.union_all(polys), sign * b), parts)
        layers[name] = layers[name].model_copy(update={"polygons": out})
    return layout.model_copy(update={"layers": layers})
