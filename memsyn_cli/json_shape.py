"""How large a design.json's layout is, counted on the JSON text's brackets before anything is parsed.

Refusing a layout past memsyn's limits (memsyn_cli.limits) must not cost what the limits bound: the
model's validation of a 60,000-polygon or 1.1 M-vertex design.json took 4–6 s before its size was
known, `json.loads` 0.7–2.4 s (it builds every coordinate as a float). Here the bytes are reduced in
C (bytes.replace, bytes.translate, re) to the brackets outside strings, and those counted in numpy:

- where a quote follows a backslash, every escape (`\\` and the character after it) is neutralised
  first, so that every quote left opens or closes a string; the strings (with any bracket in them: a
  tag, a check's detail) are dropped;
- the string `"layout"` becomes one marker byte (a control byte is never raw in JSON text); a marker
  at depth 1 followed by a colon and `{` is the top-level key, and that `{` opens the layout;
- inside the layout (depth 1 at its `{`) a polygon is an object at depth 5 (layers, a layer, its
  polygons, the polygon), a vertex an array holding no bracket at depth 7 or more (an exterior's
  `[x, y]` at 7, a hole's at 8), and a ring a run of vertices side by side.

For a design.json the model accepts, the counts are exactly what `drc.layers_size` counts on the layout
read. Brackets or quotes that do not balance are no JSON (the model's parser says where: None here). A
text with no plain top-level `"layout"` key but a `\\u` escape (JSON allows `"\\u006cayout"`) is
counted on `json.loads` instead. Only a text whose brackets could hold a layout past the limits at all
is counted (`could_exceed`).
"""

from __future__ import annotations

import json
import re

import numpy as np

KEY = 1  # the marker byte of the string "layout"
_KEPT = b'"[]{}:' + bytes([KEY])  # the colon: a key is the marker, its colon and then `{`
_DELETE = bytes(c for c in range(256) if c not in _KEPT)
_STEP = np.zeros(256, np.int8)
_STEP[[ord("["), ord("{")]], _STEP[[ord("]"), ord("}")]] = 1, -1
POLYGON_DEPTH, VERTEX_DEPTH = 5, 7  # inside the layout object (depth 1): layers 2, a layer 3, polygons 4


def could_exceed(raw: bytes, max_polygons: int, max_ring: int) -> bool:
    """Whether a JSON text could hold more polygons than max_polygons or a ring of more than max_ring vertices
    (and so more vertices than any total of at least max_ring): every polygon is an object, every vertex an
    array, so the counts of `{` and `[` bound them (0.03 s for 55 MB)."""
    return raw.count(b"{") > max_polygons or raw.count(b"[") > max_ring


def layout_size(raw: bytes) -> tuple[int, int, int] | None:
    """(polygons, vertices, largest ring's vertices) of the design.json text's layout, or None when it has
    none (a design whose mask was not drawn) or is no JSON."""
    if bytes([KEY]) in raw:
        return None  # a raw control byte: no JSON
    plain = re.sub(rb"\\.", b"__", raw, flags=re.S) if b'\\"' in raw else raw  # (no quote escaped: no need)
    s = re.sub(rb'"[^"]*"', b"", plain.replace(b'"layout"', bytes([KEY])).translate(None, _DELETE))
    if b'"' in s:
        return None  # a string that does not close
    a = np.frombuffer(s, np.uint8)
    delta = _STEP[a]
    depth = np.cumsum(delta, dtype=np.int32)
    if not len(a) or depth.min() < 0 or depth[-1] != 0:
        return None
    keys = np.flatnonzero((a[:-2] == KEY) & (depth[:-2] == 1) & (a[1:-1] == ord(":")) & (a[2:] == ord("{"))) + 2
    if not len(keys):
        return _parsed(raw) if b"\\u" in raw else None
    n = v = biggest = 0
    for k in keys:  # a key given twice: both counted (the parser keeps one; only a crafted text does it)
        j = k + int(np.argmax(depth[k:] == 1))  # the layout's closing bracket
        kind, dl, d = a[k:j + 1], delta[k:j + 1], depth[k:j + 1] - 1  # d: the depth inside the layout
        keep = dl != 0  # the brackets only (not the colons, nor a tag "layout")
        kind, dl, d = kind[keep], dl[keep], d[keep]
        opens = dl > 0
        n += int(np.count_nonzero(opens & (d == POLYGON_DEPTH) & (kind == ord("{"))))
        leaf = np.flatnonzero((opens & (kind == ord("[")) & (d >= VERTEX_DEPTH))[:-1] & (dl[1:] < 0))  # `[x, y]`
        v += len(leaf)
        if len(leaf):  # a ring: its vertices side by side, each one's `[` two after the last one's
            biggest = max(biggest, int(np.diff(np.flatnonzero(np.r_[True, np.diff(leaf) != 2, True])).max()))
    return n, v, biggest


def _parsed(raw: bytes) -> tuple[int, int, int] | None:
    """The counts on the parsed JSON (the slow way, for a text `layout_size` cannot follow)."""
    try:
        data = json.loads(raw)
    except (ValueError, RecursionError):
        return None  # the model's parser names the error
    layout = data.get("layout") if isinstance(data, dict) else None
    layers = layout.get("layers") if isinstance(layout, dict) else None
    if not isinstance(layers, dict):
        return None
    listed = lambda x: x if isinstance(x, list) else []  # noqa: E731
    polys = [p for layer in layers.values() if isinstance(layer, dict) for p in listed(layer.get("polygons"))
             if isinstance(p, dict)]
    rings = [len(r) for p in polys for r in [p.get("exterior"), *listed(p.get("holes"))] if isinstance(r, list)]
    return len(polys), sum(rings), max(rings, default=0)
