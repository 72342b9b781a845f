"""The die around the device and the printing layer: etch band, die outline, polygon text, marks.

`complete(layout, spec, name)` is the last layout step: it draws the designed device (device,
anchor, release layers) as the mask that etches to it (every edge out by the process's etch bias,
memsyn_cli.layout.etch.compensate_layout, docs/etch.md) and adds the `etch` layer (memsyn_cli.layout.etch), the `die` outline,
the design name and memsyn version as polygon text (gdstk.text, on `text` and, so that it
prints, on `etch`), and optional alignment crosses (printed). A layer missing from the spec's
layer map is not drawn.

Printed text and marks are sized for the process: gdstk's glyph strokes are 1/8 of the text
height and its thinnest features ('-', '_', the dot in '0') 1/16, so the height is at least
16 × max(minimum trench, minimum line): every etched stroke is at least a trench wide.
"""

from __future__ import annotations

import math

import gdstk
import shapely
from shapely.geometry import Polygon, box

from memsyn_cli import __version__
from memsyn_cli.layout import etch as etching
from memsyn_cli.layout.model import LayerData, Layout, PolygonData

STROKE_PER_HEIGHT = 1 / 16  # gdstk.text: the thinnest glyph feature is size / 16 (strokes size / 8)


def label(name: str) -> str:
    return f"{name} memsyn {__version__}"


def text_polygons(text: str, height: float, origin: tuple[float, float]) -> list[Polygon]:
    polys = gdstk.text(text, height, origin)
    return [Polygon(p.points) for p in polys]


def cross(cx: float, cy: float, arm: float, width: float) -> Polygon:
    return shapely.union(box(cx - arm / 2, cy - width / 2, cx + arm / 2, cy + width / 2),
                         box(cx - width / 2, cy - arm / 2, cx + width / 2, cy + arm / 2))


def _polys(geoms, tag: str) -> list[PolygonData]:
    out = []
    for g in geoms:  # snapped by GEOS to the 1 nm grid, which keeps them valid (sub-nm slivers vanish)
        for p in etching.polygons(shapely.set_precision(g, 10.0 ** -etching.GRID_DIGITS)):
            out.append(PolygonData(etching.snapped(p.exterior.coords),
                                   [etching.snapped(r.coords) for r in p.interiors], tag))
    return out


def complete(layout: Layout, spec, name: str) -> Layout:
    """The layout with its etch, die, text and mark polygons (spec: the DesignSpec)."""
    lspec, process, die = spec.layout, spec.process, spec.layout.die
    trench, tol = process.mask_trench_um, lspec.arc_tolerance_um  # the band is drawn on the mask
    wanted = set(lspec.layers)
    from memsyn_cli.layout.build import written_parts

    layout = etching.compensate_layout(layout, process, written_parts)  # the mask: every edge out by the etch bias
    si = etching.silicon(layout)
    if si.is_empty:
        return layout
    x0, y0, x1, y1 = etching.band(si, trench, tol).bounds
    m = max(die.margin_um, 2 * trench)
    feature = max(trench, process.min_line_um)
    printed = []  # text and marks: on etch too
    h = max(die.text_um, feature / STROKE_PER_HEIGHT)
    text = label(name)
    tw = h * 9 / 16 * len(text)  # gdstk's glyph advance is 9/16 of the height
    if die.text and "text" in wanted:
        xmin, ymin = math.floor(x0 - m), math.floor(y0 - 2 * m - h)
    else:
        xmin, ymin = math.floor(x0 - m), math.floor(y0 - m)
    xmax, ymax = math.ceil(max(x1 + m, xmin + tw + 2 * m)), math.ceil(y1 + m)
    new: dict[str, list[PolygonData]] = {}
    if die.text and "text" in wanted:
        glyphs = shapely.union_all(text_polygons(text, h, (xmin + m, ymin + m / 2)))
        new["text"] = _polys([glyphs], "text:" + text)
        printed.append(glyphs)
    if die.marks:
        arm = min(die.mark_um, 0.8 * m)
        width = min(max(2 * feature, arm / 10), arm / 3)
        marks = [cross(cx, cy, arm, width) for cx in (xmin + m / 2, xmax - m / 2) for cy in (ymin + m / 2, ymax - m / 2)]
        printed += marks
        new.setdefault("marker", []).extend(_polys(marks, "mark:alignment"))
    if "die" in wanted:
        new["die"] = _polys([box(xmin, ymin, xmax, ymax)], f"die:{xmax - xmin:g}x{ymax - ymin:g}um")
    if "etch" in wanted:
        undercut = (getattr(process, "undercut_um", None) or 0.0) if getattr(process, "etch", "") == "soi" else 0.0
        keep_r = max(process.min_line_um / 2, undercut)
        new["etch"] = _polys([etching.etch_region(layout, trench, tol, keep_r, printed)], "etch")
    layers = dict(layout.layers)
    for lname, polys in new.items():
        spec_l = lspec.layers[lname]
        old = layers.get(lname)
        layers[lname] = LayerData(layer=spec_l.layer, datatype=spec_l.datatype,
                                  polygons=(list(old.polygons) if old else []) + polys)
    return Layout(layers=layers, bbox_um=layout.bbox_um)
