"""mask.svg: the mask as a picture any browser shows — every layer in its KLayout colour, µm units.

A preview, not a mask: the exact geometry is in mask.gds / .oas / .dxf. Each layer is one <path>
(holes as inner rings of opposite orientation, filled nonzero, so overlapping parts of one body
stay filled). Above PREVIEW_VERTICES vertices the rings are simplified to 1/5000 of the drawing
(about a pixel at full-screen size), so a 100k-polygon mask stays a file a browser opens.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from memsyn_cli.export.lyp import style
from memsyn_cli.layout.model import Layout

PREVIEW_VERTICES = 500_000
ORDER = ("die", "etch", "device", "anchor", "release", "text", "marker", "drc")  # back to front
OUTLINE_ONLY = {"die", "marker", "drc"}


def _oriented(r: np.ndarray, ccw: bool) -> np.ndarray:
    x, y = r[:, 0], r[:, 1]
    area2 = np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)
    return r if (area2 > 0) == ccw else r[::-1]


def _simplified(rings: list[np.ndarray], tol: float) -> list[np.ndarray]:
    """Every ring simplified by tol, vectorised: one flat coordinate array in, one out."""
    import shapely

    closed = [np.vstack([r, r[:1]]) for r in rings]
    ids = np.repeat(np.arange(len(closed)), [len(c) for c in closed])
    geoms = shapely.simplify(shapely.linearrings(np.concatenate(closed), indices=ids), tol)
    coords, which = shapely.get_coordinates(geoms, return_index=True)
    ends = np.searchsorted(which, np.arange(len(geoms) + 1))
    out = [coords[a: b - 1] for a, b in zip(ends[:-1], ends[1:])]
    return [c for c in out if len(c) >= 3]


def _path_data(polys, simplify: float | None) -> str:
    rings = []
    for p in polys:
        rings.append(_oriented(p.exterior, True))
        rings += [_oriented(h, False) for h in p.holes]
    if simplify:
        rings = _simplified(rings, simplify)
    parts = []
    for r in rings:
        n = len(r)
        parts.append(("M%r %r" + " %r %r" * (n - 1) + "Z") % tuple(r.ravel().tolist()))
    return "".join(parts)


def write(layout: Layout, path: Path, title: str = "") -> None:
    ext = layout.extent() or (0.0, 0.0, 1.0, 1.0)
    x0, y0, x1, y1 = ext
    w, h = max(x1 - x0, 1e-3), max(y1 - y0, 1e-3)
    pad = 0.02 * max(w, h)
    total = sum(layer.n_vertices for layer in layout.layers.values())
    simplify = max(w, h) / 5000 if total > PREVIEW_VERTICES else None
    stroke = max(w, h) / 2000
    names = sorted(layout.layers, key=lambda n: ORDER.index(n) if n in ORDER else len(ORDER))
    with open(path, "w", encoding="utf-8") as fp:
        fp.write('<?xml version="1.0" encoding="utf-8"?>\n'
                 f'<svg xmlns="http://www.w3.org/2000/svg" width="{(w + 2 * pad) / 1000:.6g}mm" '
                 f'height="{(h + 2 * pad) / 1000:.6g}mm" viewBox="{x0 - pad!r} {-y1 - pad!r} {w + 2 * pad!r} {h + 2 * pad!r}">\n'
                 f"<title>{escape(title or 'memsyn mask')} (µm; y up)</title>\n"
                 '<g transform="scale(1,-1)" stroke-linejoin="round">\n')
        for k, name in enumerate(names):
            layer = layout.layers[name]
            if not layer.polygons:
                continue
            s = style(name, list(layout.layers).index(name))
            fill = "none" if name in OUTLINE_ONLY else s.colour
            opacity = "0.55" if name in ("etch", "release") else "0.85"
            fp.write(f'<path id="{escape(name)}" data-layer="{layer.layer}/{layer.datatype}" fill="{fill}" '
                     f'fill-opacity="{opacity}" fill-rule="nonzero" stroke="{s.colour}" stroke-width="{stroke:.6g}" d="')
            fp.write(_path_data(layer.polygons, simplify))
            fp.write('"/>\n')
        fp.write("</g>\n</svg>\n")
