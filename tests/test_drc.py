"""memsyn's DRC: each rule catches a seeded violation (and so goes red if forced to pass), clean
geometry passes, and the edge-pair rules agree with KLayout's where it is installed."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon, box

from memsyn_cli.layout import drc

RULES = drc.Rules(min_line_um=3.0, min_trench_um=5.0, grace_um=0.011, depth_um=50.0, max_aspect=10.0,
                  min_area_um2=9.0, min_hole_um2=25.0)


def layers(*polys, name="device"):
    out = []
    for p in polys:
        p = shapely.geometry.polygon.orient(p) if isinstance(p, Polygon) else p
        if isinstance(p, Polygon):
            out.append((np.asarray(p.exterior.coords)[:-1], [np.asarray(r.coords)[:-1] for r in p.interiors], ""))
        else:
            out.append((np.asarray(p, float), [], ""))
    return {name: out}


def rules_hit(lay, rules=RULES, bodies=1):
    return {v.rule for v in drc.check(lay, rules, bodies).violations}


def test_clean_rectangle_passes():
    r = drc.check(layers(box(0, 0, 100, 20)), RULES)
    assert r.passed and r.bodies == 1


def test_too_thin_beam():
    r = drc.check(layers(box(0, 0, 100, 2.5)), RULES)
    w = [v for v in r.violations if v.rule == "width"]
    assert w and w[0].value == pytest.approx(2.5) and w[0].limit == 3.0
    assert 0 <= w[0].x <= 100 and 0 <= w[0].y <= 2.5  # located on it


def test_beam_at_the_minimum_passes_within_the_grace():
    assert "width" not in rules_hit(layers(box(0, 0, 100, 3.0 - 0.005)))


def test_too_narrow_slot_in_one_body_is_a_notch():
    u = box(0, 0, 60, 40).difference(box(20, 10, 24, 50))  # a 4 µm slot, the body on both sides
    hit = {v.rule: v for v in drc.check(layers(u), RULES).violations}
    assert "notch" in hit and hit["notch"].value == pytest.approx(4.0)


def test_touching_pair_is_space_and_two_bodies():
    a, b = box(0, 0, 50, 20), box(50.0005, 0, 100, 20)  # butting 0.5 nm apart, like the old beam roots
    r = drc.check(layers(a, b), RULES)
    rules = {v.rule for v in r.violations}
    assert {"space", "connectivity"} <= rules and r.bodies == 2


def test_overlapping_pair_merges_into_one_body():
    r = drc.check(layers(box(0, 0, 50, 20), box(49, 0, 100, 20)), RULES)
    assert r.passed and r.bodies == 1


def test_9000_vertex_polygon():
    t = np.linspace(0, 2 * math.pi, 9000, endpoint=False)
    ring = np.round(np.c_[500 * np.cos(t), 500 * np.sin(t)], 3)
    assert "vertices" in rules_hit(layers(ring))


def test_off_grid_vertex():
    ring = np.array([(0, 0), (100, 0), (100, 20.0004), (0, 20)])
    hit = [v for v in drc.check(layers(ring), RULES).violations if v.rule == "grid"]
    assert hit and (hit[0].x, hit[0].y) == (100, 20.0004)


def test_acute_corner():
    tri = Polygon([(0, 0), (100, 0), (100, 100 * math.tan(math.radians(30)))])
    hit = [v for v in drc.check(layers(tri), RULES).violations if v.rule == "acute-angle"]
    assert hit and min(v.value for v in hit) == pytest.approx(30.0, abs=0.01)


def test_acute_reentrant_wedge():
    wedge = box(0, 0, 100, 100).difference(Polygon([(50, 50), (200, 50 + 150 * math.tan(math.radians(80))), (200, 50)]))
    hit = [v for v in drc.check(layers(wedge), RULES).violations if v.rule == "acute-angle"]
    assert any(v.detail == "trench corner" for v in hit)


def test_min_area():
    r = drc.check(layers(box(0, 0, 100, 20), box(200, 0, 202, 2)), RULES, None)
    assert "min-area" in {v.rule for v in r.violations}


def test_min_hole():
    plate = box(0, 0, 100, 100).difference(box(50, 50, 52, 52))
    assert "min-hole" in rules_hit(layers(plate))


def test_self_intersecting_polygon():
    bow = np.array([(0, 0), (100, 100), (100, 0), (0, 100)])
    assert "validity" in rules_hit(layers(bow), bodies=None)


def test_repeated_vertex():
    ring = np.array([(0, 0), (100, 0), (100, 0), (100, 20), (0, 20)])
    assert "validity" in rules_hit(layers(ring))


def test_aspect_ratio_against_the_etch():
    """A 6 µm slot passes a 5 µm trench rule, but not an etch that clears only 10:1 through 80 µm."""
    u = box(0, 0, 60, 40).difference(box(20, 10, 26, 50))
    deep = drc.Rules(**{**RULES.__dict__, "depth_um": 80.0})
    hit = {v.rule: v for v in drc.check(layers(u), deep).violations}
    assert set(hit) == {"aspect-ratio"} and hit["aspect-ratio"].value == pytest.approx(80 / 6)
    assert drc.check(layers(u), RULES).passed


def test_two_bodies_fail_connectivity():
    r = drc.check(layers(box(0, 0, 50, 20), box(100, 0, 150, 20)), RULES)
    assert {v.rule for v in r.violations} == {"connectivity"}


def test_links_welded_other_than_through_a_hinge():
    a, b = box(0, 0, 50, 50), box(60, 0, 110, 50)
    beam = box(45, 40, 65, 43)  # a "beam" joining them, overlapping both
    bridge = box(45, 0, 65, 10)  # and a rigid bridge as well
    tagged = {"link:a": a.union(bridge), "link:b": b, "beam:J": beam}
    out = drc.hinge_connectivity(tagged)
    assert out and "joined other than through a hinge" in out[0].detail
    assert not drc.hinge_connectivity({"link:a": a, "link:b": b, "beam:J": beam})


def test_link_without_hinge():
    out = drc.hinge_connectivity({"link:a": box(0, 0, 50, 50), "link:b": box(60, 0, 110, 50), "link:c": box(200, 0, 250, 50),
                                  "beam:J": box(45, 40, 65, 43)})
    assert any("reaches no other link" in v.detail for v in out)


def test_u_slot_end_like_klayout():
    """A slot exactly a trench wide with a semicircular end: KLayout's Euclidian metric measures
    across the end arc (edges more than 90° apart) and flags it; so does memsyn."""
    slot = shapely.geometry.LineString([(0, 0), (0, 60)]).buffer(2.5, quad_segs=64)
    plate = box(-50, -50, 50, 50).difference(slot)
    assert "notch" in rules_hit(layers(plate))


def test_circle_hole_at_the_minimum_is_flagged_like_klayout():
    t = np.linspace(0, 2 * math.pi, 400, endpoint=False)
    plate = Polygon(box(-50, -50, 50, 50).exterior.coords, [np.c_[2.5 * np.cos(t), 2.5 * np.sin(t)]])
    assert "notch" in rules_hit(layers(plate))


def test_lyrdb_and_markers(tmp_path):
    lay = layers(box(0, 0, 100, 2.5))
    r = drc.check(lay, RULES)
    text = drc.lyrdb(r, "TOP")
    assert text.count("<item>") == len(r.violations) and "<category>width</category>" in text
    drc.write_marked_gds(lay, r, {"device": (1, 0)}, (11, 0), "TOP", tmp_path / "drc.gds")
    import gdstk

    cell = gdstk.read_gds(str(tmp_path / "drc.gds")).top_level()[0]
    assert sum(1 for p in cell.polygons if (p.layer, p.datatype) == (11, 0)) == len(r.violations)


def test_agrees_with_klayout_on_seeded_shapes():
    kdb = pytest.importorskip("klayout.db")
    shapes = [box(0, 0, 100, 2.5), box(0, 0, 60, 40).difference(box(20, 10, 24, 50)),
              box(0, 0, 100, 20), box(0, 0, 60, 40).difference(box(20, 10, 26, 50))]
    for s in shapes:
        r = drc.check(layers(s), RULES)
        pts = [kdb.Point(round(x * 1000), round(y * 1000)) for x, y in list(s.exterior.coords)[:-1]]
        reg = kdb.Region(kdb.Polygon(pts)).merged()
        kw = reg.width_check(round((RULES.min_line_um - RULES.grace_um) * 1000)).count()
        ks = reg.space_check(round((RULES.min_trench_um - RULES.grace_um) * 1000)).count()
        assert bool(kw) == any(v.rule == "width" for v in r.violations)
        assert bool(ks) == any(v.rule in ("space", "notch") for v in r.violations)


def test_grid_candidates_hold_every_near_pair():
    """The grid of cells misses no pair: against all pairs by brute force, on random short and long
    edges (cells 2 × the distance wide; edges up to 40 × the distance long, crossing many cells)."""
    rng = np.random.default_rng(7)
    n, d = 700, 2.0
    a = rng.uniform(0, 60, (n, 2))
    ln = np.where(rng.random(n) < 0.1, rng.uniform(0, 80, n), rng.uniform(0, 3, n))
    t = rng.uniform(0, 2 * math.pi, n)
    b = a + ln[:, None] * np.c_[np.cos(t), np.sin(t)]
    u = (b - a) / np.maximum(ln, 1e-12)[:, None]
    pairs = [(min(i, j), max(i, j)) for ii, jj in drc._near_pairs(a, b, u, d) for i, j in zip(ii.tolist(), jj.tolist())]
    got = set(pairs)
    i, j = np.triu_indices(n, 1)
    dist, _ = drc._segment_distance(a[i], b[i], a[j], b[j])
    sec = (np.floor((np.arctan2(u[:, 1], u[:, 0]) + math.pi) / (math.pi / 4)).astype(int)) % 8
    apart = np.minimum((sec[i] - sec[j]) % 8, (sec[j] - sec[i]) % 8) >= 2
    want = {(int(x), int(y)) for x, y in zip(i[(dist < d) & apart], j[(dist < d) & apart])}
    assert want and want <= got
    e = drc.Edges(a, b, np.zeros(n, int), np.arange(n))  # no two edges adjacent
    i2, j2, *_ = drc.edge_pairs(e, d)
    assert len(set(zip(i2.tolist(), j2.tolist()))) == len(i2)  # each pair once, long edges listed piece by piece


def test_huge_drawing_with_long_diagonal_edges():
    """Edges 1.4e6 µm long at 45°: listed piece by piece, not in every cell of their boxes (that was
    10^11 cells; the GDS range check must get its turn)."""
    diamond = Polygon([(0, 0), (1e6, 1e6), (0, 2e6), (-1e6, 1e6)])
    assert drc.check(layers(diamond), RULES).passed


def test_clockwise_input_is_judged_like_counter_clockwise():
    """Rings are oriented from their area's sign: a clockwise thin beam is still a width violation
    (silicon between its edges), not a space one."""
    cw = np.array([(0, 0), (0, 2.5), (100, 2.5), (100, 0)], float)
    lay = {"device": [(cw, [], "")]}
    assert {v.rule for v in drc.check(lay, RULES).violations} == {"width"}


def test_keyhole_outlines_read_back_as_polygons_with_holes():
    """A GDS boundary with holes bridged in (export.rings.keyhole) is the polygon it came from; a
    bow-tie, and a ring that runs back over itself around no hole, stay as read (invalid)."""
    from memsyn_cli.export.rings import keyhole

    ext = np.array([(0, 0), (100, 0), (100, 100), (0, 100)], float)
    holes = [np.array([(20, 20), (20, 40), (40, 40), (40, 20)], float), np.array([(60, 60), (60, 70), (70, 70), (70, 60)], float)]
    e, hs = drc.unkeyhole(keyhole(ext, holes))
    back = Polygon(e, hs)
    assert back.is_valid and len(hs) == 2 and back.symmetric_difference(Polygon(ext, holes)).area == 0
    bow = np.array([(0, 0), (100, 100), (100, 0), (0, 100)], float)
    assert drc.unkeyhole(bow)[1] == []
    spur = np.array([(0, 0), (100, 0), (100, 50), (150, 50), (100, 50), (100, 100), (0, 100)], float)  # a zero-width spike
    assert drc.unkeyhole(spur)[1] == []


def _plate_gds(tmp_path, hole: float):
    """A 192 µm plate with square holes `hole` wide on a 12 µm pitch (a border of 6 - hole/2), on
    an anchor, as mask.gds (the holes written as keyholes)."""
    from memsyn_cli.export import gds
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    c = np.arange(6, 187, 12.0)
    hs = [np.array([(x, y), (x, y + hole), (x + hole, y + hole), (x + hole, y)]) - hole / 2 for x in c for y in c]
    lay = Layout(layers={"device": LayerData(layer=1, polygons=[PolygonData(np.array([(0, 0), (192, 0), (192, 192), (0, 192)], float), hs)]),
                         "anchor": LayerData(layer=2, polygons=[PolygonData(np.array([(0, -60), (192, -60), (192, 1), (0, 1)], float))])})
    gds.write(lay, "plate", tmp_path / "mask.gds")
    return tmp_path / "mask.gds"


def test_drc_of_a_gds_takes_the_process_from_the_manifest_or_the_options(tmp_path, cli):
    """`memsyn drc MASK.gds` without a design.json: the default process (RIE 50 µm: 10 µm trench)
    fails 4 µm holes; the manifest beside the mask (SOI 20 µm: 2 µm trench) or --spec or the
    process options make them pass; and on SOI the release checks run on the written polygons."""
    import json

    gds = _plate_gds(tmp_path, 4.0)
    code, out, _ = cli("drc", str(gds), "-o", str(tmp_path / "d"))
    assert code == 1 and "min trench 9.4 µm" in out and "from the default process" in out
    assert "<category>notch</category>" in (tmp_path / "d" / "drc.lyrdb").read_text()
    import gdstk

    marks = [p for p in gdstk.read_gds(str(tmp_path / "d" / "drc.gds")).top_level()[0].polygons if p.layer == 11]
    assert marks and len(marks) == (tmp_path / "d" / "drc.lyrdb").read_text().count("<item>")
    code, out, _ = cli("drc", str(gds), "--etch", "soi", "--depth", "20", "--undercut", "8")
    assert code == 0 and "min trench 1.8 µm" in out and "release-free ok" in out, out
    code, out, _ = cli("drc", str(gds), "--etch", "soi", "--depth", "20", "--undercut", "4")
    assert code == 1 and "release-free" in out and "not free" in out  # an 8 µm web does not release in 4 µm
    (tmp_path / "manifest.json").write_text(json.dumps({
        "process": {"etch": "soi", "depth_um": 20.0, "undercut_um": 8.0, "trench_um": 2.0},
        "layers": {"device": {"layer": 1, "datatype": 0}, "anchor": {"layer": 2, "datatype": 0}},
        "arc_tolerance_um": 0.01}))
    code, out, _ = cli("drc", str(gds))
    assert code == 0 and "manifest.json" in out and "anchor-survives ok" in out, out
    code, out, _ = cli("drc", str(gds), "--spec", "specs/fourbar_function.yaml")  # DRIE 50 µm: a 5 µm trench
    assert code == 1 and "min trench 4.4 µm" in out and "from specs/fourbar_function.yaml" in out and "notch" in out
    code, _, err = cli("drc", str(gds), "--depth", "-3")
    assert code == 2 and err.startswith("error:") and "process.depth_um" in err


def test_violations_become_failed_design_checks_with_rule_value_and_place():
    """In synth the DRC is design checks (a failed one fails the run, exit 1): one per rule, the
    failed one naming each violation's rule, value, limit and location."""
    by = {c.name: c for c in drc.checks(drc.check(layers(box(0, 0, 100, 2.5)), RULES))}
    assert set(by) == {f"drc-{r}" for r in drc.check(layers(box(0, 0, 100, 20)), RULES).checked}
    assert not by["drc-width"].passed and all(c.passed for n, c in by.items() if n != "drc-width")
    assert "width at (" in by["drc-width"].detail and "2.5µm (limit 3µm)" in by["drc-width"].detail


def test_a_design_whose_spec_todays_rules_refuse_is_bad_input(arc_design, tmp_path, cli):
    """A design.json an older memsyn wrote with an arc tolerance today's spec refuses (coarser than a
    tenth of the minimum line): `drc` of it, and of the mask.gds beside it, is one error line naming
    the field, exit 2 (was a ValidationError: exit 3)."""
    spec = {**arc_design.spec, "layout": {**arc_design.spec["layout"], "arc_tolerance_um": 0.5}}
    folder = tmp_path / "old"
    folder.mkdir()
    (folder / "design.json").write_text(arc_design.model_copy(update={"spec": spec}).to_json())
    (folder / "mask.gds").write_bytes(b"")  # the design.json beside it is read first
    for source in ("design.json", "mask.gds"):
        code, _, err = cli("drc", folder / source)
        assert code == 2 and err.count("\n") == 1 and "spec.layout.arc_tolerance_um" in err, err


def test_a_layout_that_is_not_valid_is_not_judged_by_the_drc():
    """A layout beyond GDSII's coordinate range, or with a self-intersecting polygon, fails `layout-valid`
    (the pipeline then runs no DRC on it: on a 10 m drawing it spent 44 s). Since issue 20 only a passing device
    is drawn and none spans 2.1 m, so the check is judged on layouts made for it."""
    from memsyn_cli.layout.build import validity
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData
    from memsyn_cli.limits import GDS_LIMIT_UM

    def lay(ring, bbox):
        return Layout(layers={"device": LayerData(layer=1, polygons=[PolygonData(exterior=ring, tag="t")])},
                      bbox_um=bbox)

    sq = [[0, 0], [10, 0], [10, 10], [0, 10]]
    assert validity(lay(sq, (0, 0, 10, 10))).passed
    x0 = 1.01 * GDS_LIMIT_UM
    far = validity(lay([[x + x0, y] for x, y in sq], (x0, 0, x0 + 10, 10)))
    assert not far.passed and "beyond GDSII" in far.detail
    bow = validity(lay([[0, 0], [10, 10], [10, 0], [0, 10]], (0, 0, 10, 10)))  # a bow tie crosses itself
    assert not bow.passed and "device/t" in bow.detail


def test_the_pipeline_runs_no_drc_on_a_layout_that_is_not_valid(monkeypatch):
    """The pipeline's side of it (each candidate's mask is judged in the design loop, memsyn_cli.layout.mask):
    with GDSII's range lowered to 100 µm the example four-bar (1 mm) is drawn "beyond" it, fails layout-valid,
    gets one `drc` check saying it was not run, no drc-* rule checks, and fails."""
    import yaml

    from memsyn_cli.layout import build
    from memsyn_cli.pipeline import run
    from memsyn_cli.spec.design import DesignSpec
    from tests.common import fourbar_spec

    monkeypatch.setattr(build, "GDS_LIMIT_UM", 100.0)
    d = run(DesignSpec.model_validate(yaml.safe_load(fourbar_spec("t-range"))))
    by = {c.name: c for c in d.checks}
    assert not by["layout-valid"].passed and "beyond GDSII" in by["layout-valid"].detail
    assert not by["drc"].passed and "not run" in by["drc"].detail
    assert not any(n.startswith("drc-") for n in by) and not d.passed
