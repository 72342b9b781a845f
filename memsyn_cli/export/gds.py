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
import numpy as np

from memsyn_cli.export.rings import MAX_POINTS, outlines
from memsyn_cli.layout.model import Layout

TIMESTAMP = datetime.datetime(2000, 1, 1)  # byte-identical files for identical designs
UNIT, PRECISION = 1e-6, 1e-9


def cell_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_$?]", "_", name)[:32] or "TOP"


def _complex(pts: np.ndarray) -> np.ndarray:
    """The (N, 2) vertices as N complex numbers, a view without a copy: gdstk reads a complex array
    about 4x faster than (x, y) rows (0.13 against 0.49 µs a vertex, gdstk 1.0), to the same points."""
    return np.ascontiguousarray(pts, dtype=np.float64).view(np.complex128)[:, 0]


def library(layout: Layout, name: str, max_points: int = MAX_POINTS) -> gdstk.Library:
    lib = gdstk.Library(name="MEMSYN", unit=UNIT, precision=PRECISION)
    cell = lib.new_cell(cell_name(name))
    memo: dict = {}  # a shape repeated over the mask is keyholed and split once (rings.outlines)
    for layer in layout.layers.values():
        ld = dict(layer=layer.layer, datatype=layer.datatype)
        cell.add(*[gdstk.Polygon(_complex(pts), **ld) for p in layer.polygons for pts in outlines(p, max_points, memo)])
    return lib


def write(layout: Layout, name: str, path: Path, max_points: int = MAX_POINTS) -> None:
    library(layout, name, max_points).write_gds(str(path), max_points=max_points, timestamp=TIMESTAMP)


def write_oas(layout: Layout, name: str, path: Path, max_points: int = MAX_POINTS) -> None:
    """OASIS: the same cell, compressed, with a CRC32 for the reader to verify (no timestamp in the format)."""
    library(layout, name, max_points).write_oas(str(path), compression_level=6, detect_rectangles=True,
                                                detect_trapezoids=True, validation="crc32")
