"""GDSII and OASIS through gdstk: 1 µm user unit, 1 nm database grid, one flat cell, fixed timestamp.

Flat, not a hierarchy of hinge cells: the mechanism's hinges sit at arbitrary angles, and an
arbitrary-angle reference leaves 1 nm gaps where it meets the flat silicon (DESIGN.md §5).
Polygons have no holes (keyhole outlines) and at most MAX_POINTS vertices (larger ones are
fractured before writing; gdstk's own default of 199 would silently fracture every arc).
"""

from __future__ import annotations

import datetime
import re
from pathlib import Path

import gdstk

from memsyn_cli.export.rings import MAX_POINTS, outlines
from memsyn_cli.layout.model import Layout

TIMESTAMP = datetime.datetime(2000, 1, 1)  # byte-identical files for identical designs
UNIT, PRECISION = 1e-6, 1e-9


def cell_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_$?]", "_", name)[:32] or "TOP"


def library(layout: Layout, name: str, max_points: int = MAX_POINTS) -> gdstk.Library:
    lib = gdstk.Library(name="MEMSYN", unit=UNIT, precision=PRECISION)
    cell = lib.new_cell(cell_name(name))
    for layer in layout.layers.values():
        ld = dict(layer=layer.layer, datatype=layer.datatype)
        cell.add(*[gdstk.Polygon(pts, **ld) for p in layer.polygons for pts in outlines(p, max_points)])
    return lib


def write(layout: Layout, name: str, path: Path, max_points: int = MAX_POINTS) -> None:
    library(layout, name, max_points).write_gds(str(path), max_points=max_points, timestamp=TIMESTAMP)


def write_oas(layout: Layout, name: str, path: Path, max_points: int = MAX_POINTS) -> None:
    """OASIS: the same cell, compressed, with a CRC32 for the reader to verify (no timestamp in the format)."""
    library(layout, name, max_points).write_oas(str(path), compression_level=6, detect_rectangles=True,
                                                detect_trapezoids=True, validation="crc32")
