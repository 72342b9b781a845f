"""DXF: closed zero-width polylines in µm on layers named L<layer>D<datatype>.

R2010 by default (LWPOLYLINE needs R2000+); R12 for shops that ask, with POLYLINE entities.
$INSUNITS = 13 (µm) where the version carries it; KLayout ignores it, so the unit is also in
the manifest and the README.

**Lean**: ezdxf writes the document around the geometry (header, classes, tables with the
layers, blocks, objects), and memsyn writes the ENTITIES section itself, streamed, in exactly the
tags ezdxf would write (`document()` builds the same file through ezdxf's entity API; a test
checks the two are byte-identical). ezdxf spends about 30 µs per vertex on its entity objects
and tag writer; a mask of 100k 200-vertex polygons would take ten minutes.

**Deterministic**: ezdxf's fixed test metadata (no dates, no GUIDs), and the CLASSES section —
which ezdxf fills from a Python `set` of the entity types in use, so its order follows
PYTHONHASHSEED — is filled beforehand in sorted order. Same design, same bytes, in any process.
"""

from __future__ import annotations

import io
from contextlib import contextmanager
from pathlib import Path

import ezdxf
from ezdxf.lldxf.const import DXF12
from ezdxf.sections.classes import REQ_R2004, REQUIRED_CLASSES

from memsyn_cli.export.rings import outlines
from memsyn_cli.layout.model import Layout

VERSIONS = {"R2010": "R2010", "R2000": "R2000", "R12": "R12"}
SECTION = "  0\nSECTION\n  2\nENTITIES\n"


def layer_name(layer: int, datatype: int) -> str:
    return f"L{layer}D{datatype}"


def _outlines(layout: Layout):
    """(DXF layer name, outline array) of every polygon, in layer then polygon order."""
    memo: dict = {}  # a shape repeated over the mask is keyholed and split once (rings.outlines)
    for layer in layout.layers.values():
        lname = layer_name(layer.layer, layer.datatype)
        for p in layer.polygons:
            for pts in outlines(p, memo=memo):
                yield lname, pts


def _skeleton(layout: Layout, version: str):
    doc = ezdxf.new(VERSIONS[version], units=0 if version == "R12" else 13)  # $INSUNITS 13: micrometres
    for layer in layout.layers.values():
        lname = layer_name(layer.layer, layer.datatype)
        if lname not in doc.layers:
            doc.layers.add(lname)
    return doc


def _sorted_classes(doc) -> None:
    """Register the CLASSES entries in a fixed order before ezdxf adds them from a set."""
    if doc.dxfversion <= DXF12:
        return
    doc.commit_pending_changes()
    for name in REQUIRED_CLASSES.get(doc.dxfversion, REQ_R2004):
        doc.classes.add_class(name)
    for name in sorted(doc.entitydb.dxf_types_in_use()):
        doc.classes.add_class(name)


@contextmanager
def _fixed_metadata():
    old = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True  # no dates or GUIDs in the header
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = old


def document(layout: Layout, version: str = "R2010"):
    """The same drawing through ezdxf's entity API (slow; the reference for the lean writer)."""
    doc = _skeleton(layout, version)
    msp = doc.modelspace()
    for lname, pts in _outlines(layout):
        xy = pts.tolist()
        if version == "R12":
            msp.add_polyline2d(xy, close=True, dxfattribs={"layer": lname})
        else:
            msp.add_lwpolyline(xy, close=True, dxfattribs={"layer": lname})
    return doc


def write_reference(layout: Layout, path: Path, version: str = "R2010") -> None:
    """Write through ezdxf's entity API: the slow path the lean writer must reproduce byte for byte."""
    with _fixed_metadata():
        doc = document(layout, version)
        _sorted_classes(doc)
        doc.saveas(str(path))


def _lwpolyline(h: int, owner: str, lname: str, pts) -> str:
    n = len(pts)
    head = (f"  0\nLWPOLYLINE\n  5\n{h:X}\n330\n{owner}\n100\nAcDbEntity\n  8\n{lname}\n"
            f"100\nAcDbPolyline\n 90\n{n}\n 70\n1\n")
    return head + (" 10\n%r\n 20\n%r\n" * n) % tuple(pts.ravel().tolist())


def _polyline12(h: int, lname: str, pts) -> str:
    """R12 POLYLINE: handles as ezdxf assigns them — polyline h, its SEQEND h+1, vertices h+2..."""
    n = len(pts)
    head = f"  0\nPOLYLINE\n  5\n{h:X}\n  8\n{lname}\n 66\n1\n 10\n0.0\n 20\n0.0\n 30\n0.0\n 70\n1\n"
    flat = pts.ravel().tolist()
    args = []
    for k in range(n):
        args += (f"{h + 2 + k:X}", lname, flat[2 * k], flat[2 * k + 1])
    body = ("  0\nVERTEX\n  5\n%s\n  8\n%s\n 10\n%r\n 20\n%r\n 30\n0.0\n 70\n0\n" * n) % tuple(args)
    return head + body + f"  0\nSEQEND\n  5\n{h + 1:X}\n  8\n{lname}\n"


def write(layout: Layout, path: Path, version: str = "R2010") -> None:
    """The DXF file: ezdxf's document with memsyn's streamed ENTITIES section."""
    polys = list(_outlines(layout))
    with _fixed_metadata():
        doc = _skeleton(layout, version)
        gen = doc.entitydb.handles
        start = int(str(gen), 16)
        used = sum(len(p) + 2 for _, p in polys) if version == "R12" else len(polys)
        gen.reset(f"{start + used:X}")  # the handles the entities would take, so $HANDSEED is right
        _sorted_classes(doc)
        buf = io.StringIO()
        doc.write(buf)
        text = buf.getvalue()
        owner = doc.modelspace().block_record_handle
        encoding = doc.output_encoding
    cut = text.index(SECTION) + len(SECTION)
    assert text.startswith("  0\nENDSEC\n", cut), "ezdxf wrote entities of its own into the modelspace"
    with open(path, "w", encoding=encoding, errors="dxfreplace") as fp:
        fp.write(text[:cut])
        h = start
        for lname, pts in polys:
            if version == "R12":
                fp.write(_polyline12(h, lname, pts))
                h += len(pts) + 2
            else:
                fp.write(_lwpolyline(h, owner, lname, pts))
                h += 1
        fp.write(text[cut:])
