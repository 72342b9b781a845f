"""`memsyn verify`: memsyn's DRC and KLayout's on the same mask.gds, rule by rule.

An independent cross-check: a synthesised mask is clean for both engines; then violations seeded
into a copy of its mask.gds with gdstk, one per rule, each far from the device and from the others,
must each be found by BOTH engines at the seed (a test fails if either engine misses one), and
verify exits 1. A repeated vertex, which KLayout's reader drops, is a disagreement (exit 1)."""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest

kdb = pytest.importorskip("klayout.db")
gdstk = pytest.importorskip("gdstk")

from memsyn_cli.commands import verify  # noqa: E402
from memsyn_cli.layout import drc  # noqa: E402


@pytest.fixture(scope="module")
def folder(arc_design, tmp_path_factory):
    """The arc-generator example (RIE 50 µm: 3 µm line, 10 µm trench) written as mask.gds + design.json
    (the conftest's session design: no synthesis of its own)."""
    from memsyn_cli.export.files import write_design_folder

    assert arc_design.passed
    return write_design_folder(arc_design, tmp_path_factory.mktemp("verify"), ["json", "gds"])


def _rules(folder):
    from memsyn_cli.commands.drc import inputs

    return inputs(folder / "mask.gds")[1]


def _square(x, y, s):
    return [(x, y), (x + s, y), (x + s, y + s), (x, y + s)]


def _seeds(x0, y0, rules):
    """{rule: (polygons on the device layer, the box (x0, y0, x1, y1) where the rule must be found)},
    one per rule, 400 µm apart, sized from the process's limits."""
    w, g = rules.min_line_um, rules.min_trench_um
    at = lambda k: (x0 + 400 * k, y0)  # noqa: E731
    out = {}
    x, y = at(0)
    out["width"] = [[(x, y), (x + 100, y), (x + 100, y + w / 2), (x, y + w / 2)]]  # a sliver half a line wide
    x, y = at(1)
    out["space"] = [_square(x, y, 100), _square(x + 100 + g / 2, y, 100)]  # two pads a half trench apart
    x, y = at(2)
    s = g / 2  # a slot half a trench wide, 60 µm into one pad
    out["notch"] = [[(x, y), (x + 100, y), (x + 100, y + 100), (x + 50 + s / 2, y + 100), (x + 50 + s / 2, y + 40),
                     (x + 50 - s / 2, y + 40), (x + 50 - s / 2, y + 100), (x, y + 100)]]
    x, y = at(3)
    out["acute-angle"] = [[(x, y), (x + 100, y), (x + 100, y + 100), (x + 60, y + 100), (x + 50, y + 300), (x + 40, y + 100),
                           (x, y + 100)]]  # a 5.7° spike on a pad
    x, y = at(4)
    out["min-area"] = [_square(x, y, 0.8 * w)]  # a tiny island
    x, y = at(5)
    h = 0.8 * g  # a tiny square hole in a pad (written as a keyhole)
    out["min-hole"] = gdstk.boolean(gdstk.Polygon(_square(x, y, 100)), gdstk.Polygon(_square(x + 50, y + 50, h)), "not", layer=1)
    x, y = at(6)
    out["grid"] = [[(x, y), (x + 100, y), (x + 100, y + 100.0004), (x, y + 100)]]  # a vertex 0.4 nm off the grid
    x, y = at(7)
    t = np.linspace(0, 2 * math.pi, 9000, endpoint=False)
    out["vertices"] = [np.round(np.c_[x + 150 + 150 * np.cos(t), y + 150 + 150 * np.sin(t)], 3)]  # 9000 vertices
    x, y = at(8)
    out["validity"] = [[(x, y), (x + 100, y + 100), (x + 100, y), (x, y + 100)]]  # a bow-tie (self-overlapping)
    boxes = {r: (x0 + 400 * k - 1, y0 - 1, x0 + 400 * k + 301, y0 + 301) for k, r in enumerate(out)}
    return {r: (out[r], boxes[r]) for r in out}


def _seeded(folder, dest, polygons, precision=1e-9, process=None):
    """A copy of the folder with polygons added to the device layer (1/0) of mask.gds, at `precision`
    (m), and the design.json's process fields updated by `process`."""
    dest.mkdir()
    design = json.loads((folder / "design.json").read_text(encoding="utf-8"))
    design["spec"]["process"].update(process or {})
    (dest / "design.json").write_text(json.dumps(design), encoding="utf-8")
    lib = gdstk.read_gds(str(folder / "mask.gds"))
    top = lib.top_level()[0]
    for p in polygons:
        top.add(p if isinstance(p, gdstk.Polygon) else gdstk.Polygon(p, layer=1, datatype=0))
    lib.precision = precision
    lib.write_gds(str(dest / "mask.gds"), max_points=10_000)  # no fracturing: every polygon as drawn
    return dest


def _inside(points, box):
    return [(x, y) for x, y in points if box[0] <= x <= box[2] and box[1] <= y <= box[3]]


def test_a_synthesised_mask_is_clean_for_both_engines(folder, cli):
    rows, _ = verify.compare(folder)
    by = {r.rule: r for r in rows}
    assert set(verify.COMPARED) <= set(by) and "hinge-connectivity" in by
    assert all(r.clean and r.agree for r in rows), [r for r in rows if not (r.clean and r.agree)]
    assert by["bodies"].memsyn == by["bodies"].klayout == 1
    code, out, _ = cli("verify", folder)
    assert code == 0 and "the two engines agree; clean" in out and "memsyn-only" in out
    code, out, _ = cli("verify", folder, "--json")
    got = json.loads(out)
    assert code == 0 and got["clean"] and got["agree"] and {r["rule"] for r in got["rules"]} == set(by)


@pytest.mark.filterwarnings("ignore:Saved file uses unofficially supported extensions")  # the 9000-vertex boundary
def test_each_seeded_violation_is_found_by_both_engines(folder, tmp_path, cli):
    """One seed per rule, in one copy of the mask (written at 0.1 nm so that a vertex can be off the
    1 nm grid): each engine must report that rule at that seed."""
    lib = gdstk.read_gds(str(folder / "mask.gds"))
    (_, y0), (x1, _) = lib.top_level()[0].bounding_box()
    seeds = _seeds(x1 + 500, y0, _rules(folder))
    dest = _seeded(folder, tmp_path / "seeded", [p for polys, _ in seeds.values() for p in polys], precision=1e-10)
    by = {r.rule: r for r in verify.compare(dest)[0]}
    missed = {rule: (len(_inside(by[rule].memsyn_at, box)), len(_inside(by[rule].klayout_at, box)))
              for rule, (_, box) in seeds.items()}
    assert all(m and k for m, k in missed.values()), sorted(missed.items())  # (memsyn, KLayout) findings at each seed
    assert by["bodies"].memsyn == by["bodies"].klayout > 1  # the seeds are bodies of their own
    assert all(r.agree for r in by.values())
    code, out, _ = cli("verify", dest)
    assert code == 1 and "NOT clean" in out and "at (" in out


def test_aspect_ratio_and_a_disagreement(folder, tmp_path, cli):
    """With a 5 µm min trench the 50 µm RIE etch (5:1) still needs 10 µm openings: a 7 µm slot passes
    the trench rule and fails the aspect ratio, for both engines. A repeated vertex is invalid for
    memsyn; KLayout's reader drops it: the engines disagree, exit 1."""
    lib = gdstk.read_gds(str(folder / "mask.gds"))
    (_, y0), (x, _) = lib.top_level()[0].bounding_box()
    x, y = x + 500, y0
    slot = [(x, y), (x + 100, y), (x + 100, y + 100), (x + 53.5, y + 100), (x + 53.5, y + 40), (x + 46.5, y + 40),
            (x + 46.5, y + 100), (x, y + 100)]
    repeated = [(x + 400, y), (x + 500, y), (x + 500, y), (x + 500, y + 100), (x + 400, y + 100)]
    dest = _seeded(folder, tmp_path / "aspect", [slot, repeated], process={"min_trench_um": 5.0})
    by = {r.rule: r for r in verify.compare(dest)[0]}
    box = (x, y, x + 100, y + 100)
    assert _inside(by["aspect-ratio"].memsyn_at, box) and _inside(by["aspect-ratio"].klayout_at, box)
    assert not by["notch"].memsyn and not by["notch"].klayout  # 7 µm > 5 µm: the trench rule passes it
    assert by["validity"].memsyn and not by["validity"].klayout and not by["validity"].agree
    code, out, _ = cli("verify", dest)
    assert code == 1 and "DISAGREE" in out


def test_bad_folder_is_exit_2(tmp_path, cli):
    code, _, err = cli("verify", tmp_path)
    assert code == 2 and err.startswith("error:") and "needs mask.gds and design.json" in err
    (tmp_path / "mask.gds").write_text("not a gds")
    (tmp_path / "design.json").write_text("{}")
    code, _, err = cli("verify", tmp_path)
    assert code == 2 and err.startswith("error:")


def test_corner_pairs_are_the_acute_angle_rule_not_width():
    """KLayout's width check reports an acute corner as a pair of its two edges at distance 0; memsyn
    counts it as `acute-angle` only: the pair is left out of the width count (and a pair of two
    facing edges is not)."""
    tri = kdb.Region(kdb.Polygon([kdb.Point(0, 0), kdb.Point(100000, 0), kdb.Point(100000, 57735)]))
    pairs = list(tri.width_check(2989).each())
    assert pairs and all(verify._corner_pair(p) for p in pairs)
    beam = kdb.Region(kdb.Box(0, 0, 100000, 2500))
    assert [verify._corner_pair(p) for p in beam.width_check(2989).each()] == [False]
    assert drc.MAX_VERTICES == 4000


def test_a_pinch_is_found_by_both_engines(folder, tmp_path):
    """Four pads whose union is one body with a hole that touches the outline at one point: the
    silicon narrows to zero width there across a zero-width trench. No edge pair faces across a
    point, so the check is its own (drc._pinches); KLayout's width and notch checks find it as two
    edges ending at one point, which is not an acute corner (verify._corner_pair keeps it)."""
    lib = gdstk.read_gds(str(folder / "mask.gds"))
    (_, y0), (x, _) = lib.top_level()[0].bounding_box()
    x, y = x + 500, y0 + 100
    pads = [[(x + a, y + b), (x + c, y + b), (x + c, y + d), (x + a, y + d)]
            for a, b, c, d in ((0, 0, 100, 100), (100, 100, 200, 200), (-100, 0, 0, 300), (-100, 200, 200, 300))]
    dest = _seeded(folder, tmp_path / "pinch", pads)
    by = {r.rule: r for r in verify.compare(dest)[0]}
    at = (x + 99, y + 99, x + 101, y + 101)
    for rule in ("width", "notch"):
        assert _inside(by[rule].memsyn_at, at) and _inside(by[rule].klayout_at, at), rule
    assert by["bodies"].memsyn == by["bodies"].klayout == 2  # the device and the pinched pads
