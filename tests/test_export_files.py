"""The mask files: each promise (byte-identical DXF, hashes, round trips, layer names) checked
against an independent reader — ezdxf, gdstk, XML — never against memsyn's own earlier output."""

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import ezdxf
import gdstk
import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from memsyn_cli.export import dxf, gds, lyp, svg
from memsyn_cli.export.files import write_files
from memsyn_cli.export.rings import MAX_POINTS, outlines
from memsyn_cli.layout.layers import DEFAULT_LAYERS
from memsyn_cli.layout.model import LayerData, Layout, PolygonData

ROOT = Path(__file__).resolve().parents[1]


def by_layer_gdstk(polys):
    out = {}
    for p in polys:
        out.setdefault((p.layer, p.datatype), []).append(p)
    return out


def model_polys(layer: LayerData):
    return [gdstk.Polygon(o) for p in layer.polygons for o in outlines(p)]


def xor_area(a, b) -> float:
    return sum(p.area() for p in gdstk.boolean(a, b, "xor", precision=1e-4))


# --- DXF -------------------------------------------------------------------------------------

DXF_SCRIPT = ("import sys; from memsyn_cli.design import load; from memsyn_cli.export import dxf; "
              "dxf.write(load(sys.argv[1]).layout, sys.argv[2], sys.argv[3])")


@pytest.mark.parametrize("version", ["R2010", "R12"])
def test_dxf_byte_identical_across_processes_and_hash_seeds(platform_design, tmp_path, version):
    """ezdxf orders the CLASSES section by a set of type names: seeds 1 and 5 order it differently
    (checked by hand with memsyn's sorting removed: the two files differ)."""
    src = tmp_path / "design.json"
    src.write_text(platform_design.to_json())
    outs = []
    for seed in ("1", "5"):
        out = tmp_path / f"m{seed}.dxf"
        env = {**os.environ, "PYTHONHASHSEED": seed}
        subprocess.run([sys.executable, "-c", DXF_SCRIPT, str(src), str(out), version], cwd=ROOT, env=env, check=True)
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]
    if version != "R12":
        assert b"CLASSES" in outs[0]


@pytest.mark.parametrize("version", ["R2010", "R12"])
def test_lean_dxf_is_byte_identical_to_ezdxf_entity_api(platform_design, tmp_path, version):
    """The streamed ENTITIES section is exactly what ezdxf's own entities would write."""
    dxf.write(platform_design.layout, tmp_path / "lean.dxf", version)
    dxf.write_reference(platform_design.layout, tmp_path / "ref.dxf", version)
    assert (tmp_path / "lean.dxf").read_bytes() == (tmp_path / "ref.dxf").read_bytes()


def test_gds_xor_dxf_below_a_thousandth_square_micron(platform_design, tmp_path):
    d = platform_design
    gds.write(d.layout, d.name, tmp_path / "m.gds")
    dxf.write(d.layout, tmp_path / "m.dxf")
    (cell,) = gdstk.read_gds(str(tmp_path / "m.gds")).top_level()
    from_gds = by_layer_gdstk(cell.polygons)
    msp = ezdxf.readfile(str(tmp_path / "m.dxf")).modelspace()
    assert ezdxf.readfile(str(tmp_path / "m.dxf")).header["$INSUNITS"] == 13
    total = 0.0
    for name, layer in d.layout.layers.items():
        lname = dxf.layer_name(layer.layer, layer.datatype)
        from_dxf = [gdstk.Polygon(np.asarray(e.get_points("xy"))) for e in msp.query(f'LWPOLYLINE[layer=="{lname}"]')]
        g = from_gds.get((layer.layer, layer.datatype), [])
        assert len(from_dxf) == len(g), name
        total += xor_area(g, from_dxf)
    assert total < 1e-3
    assert sum(len(v) for v in from_gds.values()) > 50  # the comparison saw the mask, not nothing


def test_oasis_round_trip(platform_design, tmp_path):
    d = platform_design
    gds.write_oas(d.layout, d.name, tmp_path / "m.oas")
    lib = gdstk.read_oas(str(tmp_path / "m.oas"))
    (cell,) = lib.top_level()
    got = by_layer_gdstk(cell.polygons)
    assert lib.precision == pytest.approx(1e-9)
    for name, layer in d.layout.layers.items():
        mine = model_polys(layer)
        theirs = got.get((layer.layer, layer.datatype), [])
        area = sum(p.area() for p in mine)
        assert sum(p.area() for p in theirs) == pytest.approx(area, rel=1e-9, abs=1e-9), name
        assert xor_area(mine, theirs) < 1e-6, name


def test_gds_and_oas_are_reproducible(platform_design, tmp_path):
    d = platform_design
    for k in (1, 2):
        gds.write(d.layout, d.name, tmp_path / f"m{k}.gds")
        gds.write_oas(d.layout, d.name, tmp_path / f"m{k}.oas")
    assert (tmp_path / "m1.gds").read_bytes() == (tmp_path / "m2.gds").read_bytes()
    assert (tmp_path / "m1.oas").read_bytes() == (tmp_path / "m2.oas").read_bytes()


# --- polygons of more than 4000 vertices ----------------------------------------------------------

def star(n: int, r0=100.0, r1=120.0) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = np.where(np.arange(n) % 2 == 0, r0, r1)
    return np.round(np.c_[r * np.cos(t), r * np.sin(t)], 3)


@pytest.mark.parametrize("max_points", [MAX_POINTS, 500])
def test_large_polygons_split_and_union_back(tmp_path, max_points):
    big = PolygonData(star(9000))
    holed = PolygonData(star(6000, 300, 310), [star(400, 50, 60)])
    layout = Layout(layers={"device": LayerData(layer=1, polygons=[big, holed])})
    gds.write(layout, "big", tmp_path / "big.gds", max_points=max_points)
    (cell,) = gdstk.read_gds(str(tmp_path / "big.gds")).top_level()
    assert len(cell.polygons) > 2
    assert max(len(p.points) for p in cell.polygons) <= max_points
    union = shapely.union_all([shapely.make_valid(Polygon(p.points)) for p in cell.polygons])  # keyholes: merged
    original = shapely.union_all([Polygon(p.exterior, p.holes) for p in (big, holed)])
    assert union.symmetric_difference(original).area < 1e-3
    assert union.area == pytest.approx(original.area, rel=1e-9)


# --- manifest, lyp, svg ------------------------------------------------------------------------

def test_manifest_hashes_match_the_files(platform_design, tmp_path):
    written = write_files(platform_design, tmp_path, ["json", "dxf", "gds", "oas", "svg"])
    names = {p.name for p in written}
    assert {"mask.gds", "mask.oas", "mask.dxf", "mask.svg", "mask.lyp", "manifest.json"} <= names
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert set(m["files"]) == names - {"manifest.json"}
    for name, entry in m["files"].items():
        data = (tmp_path / name).read_bytes()
        import hashlib

        assert entry["sha256"] == hashlib.sha256(data).hexdigest(), name
        assert entry["bytes"] == len(data)
    assert m["printing_layer"] == "etch" and "dark field" in m["polarity"]
    assert m["units"]["database_unit_m"] == 1e-9 and m["memsyn_version"]
    assert m["layers"]["etch"]["layer"] == 3 and m["layers"]["device"]["layer"] == 1


def test_lyp_is_xml_and_names_every_layer(platform_design, tmp_path):
    layout = platform_design.layout
    lyp.write(layout, tmp_path / "m.lyp")
    root = ET.parse(tmp_path / "m.lyp").getroot()
    assert root.tag == "layer-properties"
    props = root.findall("properties")
    sources = [p.findtext("source") for p in props]
    assert sources == [f"{l.layer}/{l.datatype}@1" for l in layout.layers.values()]
    for p, name in zip(props, layout.layers):
        assert p.findtext("name").startswith(f"{name} ")
        assert p.findtext("fill-color").startswith("#")
    assert set(layout.layers) == set(DEFAULT_LAYERS)


def _svg_paths(path: Path) -> dict[str, list[np.ndarray]]:
    root = ET.parse(path).getroot()
    out = {}
    for el in root.iter("{http://www.w3.org/2000/svg}path"):
        rings = []
        for chunk in el.get("d").split("Z"):
            if chunk.strip():
                v = np.array(chunk.strip().lstrip("M").split(), dtype=float).reshape(-1, 2)
                rings.append(v)
        out[el.get("id")] = rings
    return out


def test_svg_draws_every_layer_exactly(platform_design, tmp_path):
    layout = platform_design.layout
    svg.write(layout, tmp_path / "m.svg", platform_design.name)
    paths = _svg_paths(tmp_path / "m.svg")
    for name, layer in layout.layers.items():
        if not layer.polygons:
            assert name not in paths
            continue
        signed = sum(np.dot(r[:, 0], np.roll(r[:, 1], -1)) - np.dot(np.roll(r[:, 0], -1), r[:, 1]) for r in paths[name]) / 2
        area = sum(Polygon(p.exterior, p.holes).area for p in layer.polygons)
        assert signed == pytest.approx(area, rel=1e-9), name  # holes wound the other way subtract


def test_svg_of_a_huge_layout_is_simplified(monkeypatch, tmp_path):
    monkeypatch.setattr(svg, "PREVIEW_VERTICES", 1000)
    polys = [PolygonData(star(4000 + 2 * k) + [1000 * k, 0]) for k in range(3)]
    layout = Layout(layers={"device": LayerData(layer=1, polygons=polys)})
    svg.write(layout, tmp_path / "m.svg")
    rings = _svg_paths(tmp_path / "m.svg")["device"]
    assert len(rings) == 3 and sum(len(r) for r in rings) < 3 * 4000
    for ring, p in zip(rings, polys):  # within the tolerance of the original (1/5000 of the drawing)
        assert Polygon(ring).symmetric_difference(Polygon(p.exterior)).area < 0.05 * Polygon(p.exterior).area


# --- the commands ------------------------------------------------------------------------------

def test_export_oas_flag(platform_design, tmp_path, cli):
    src = tmp_path / "design.json"
    src.write_text(platform_design.to_json())
    code, out, _ = cli("export", src, "--oas", "-o", tmp_path / "o")
    assert code == 0
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["manifest.json", "mask.lyp", "mask.oas"]
    lib = gdstk.read_oas(str(tmp_path / "o" / "mask.oas"))
    assert len(lib.top_level()[0].polygons) > 50
