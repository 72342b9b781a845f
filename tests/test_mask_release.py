"""SOI release: a plate with its holes comes free, one without does not; anchors survive or not."""

from __future__ import annotations

import math

import shapely
from shapely.geometry import box

from memsyn_cli.layout import release
from memsyn_cli.spec.material import ProcessSpec

SOI = ProcessSpec(etch="soi", depth_um=25, undercut_um=5.0)


def test_pitch_keeps_the_web_within_sqrt2_u():
    web = SOI.hole_pitch_um - SOI.hole_um
    assert web <= math.sqrt(2) * SOI.undercut_um


def test_plate_with_holes_comes_free_and_without_does_not():
    p, hs = release.plate(200.0, SOI, SOI.min_line_um)
    assert len(hs) > 50
    perforated = p.difference(shapely.union_all(hs))
    assert release.free(perforated, SOI.undercut_um)
    assert not release.free(p, SOI.undercut_um)  # a body that cannot release
    (c,) = [c for c in release.checks({"plate": p}, {}, SOI) if c.name == "release-free"]
    assert not c.passed


def test_holes_keep_out_of_hinges():
    p = box(0, 0, 200, 200)
    keep = box(80, 80, 120, 120)
    hs = release.holes(p, keep, SOI.hole_um, SOI.hole_pitch_um, SOI.min_line_um)
    assert hs and all(h.distance(keep) >= SOI.min_line_um - 1e-9 for h in hs)
    assert all(p.buffer(-SOI.min_line_um + 1e-9).contains(h) for h in hs)


def test_anchor_survives_only_when_wide_enough():
    u, m = SOI.undercut_um, SOI.anchor_margin_um
    assert release.survives(box(0, 0, 100, 2 * u + m + 0.1), u, m)
    assert not release.survives(box(0, 0, 100, 8.0), u, m)  # today's 8 µm anchor bar: freed by the HF
    (c,) = [c for c in release.checks({}, {"ground": box(0, 0, 100, 8.0)}, SOI) if c.name == "anchor-survives"]
    assert not c.passed


def _layers(plate, anchor):
    import numpy as np

    ring = lambda r: np.asarray(r.coords)[:-1]  # noqa: E731
    return {"device": [(ring(plate.exterior), [ring(h) for h in plate.interiors], "link:plate")],
            "anchor": [(ring(anchor.exterior), [], "link:frame")]}


def test_release_judged_on_the_written_polygons():
    """The perforated plate on its anchor comes free; the same plate without holes does not, even
    though its oxide runs on from the anchor's; an anchor narrower than 2u + margin is lost."""
    p, hs = release.plate(200.0, SOI, SOI.min_line_um)
    perforated = p.difference(shapely.union_all(hs))
    anchor = box(0, -80, 200, 1)
    ok = {c.name: c for c in release.written_checks(_layers(perforated, anchor), SOI)}
    assert ok["release-free"].passed and ok["anchor-survives"].passed
    stuck = {c.name: c for c in release.written_checks(_layers(p, anchor), SOI)}
    assert not stuck["release-free"].passed and "plate" in stuck["release-free"].detail
    thin = box(0, -300, 200, -300 + 2 * SOI.undercut_um + SOI.anchor_margin_um - 0.5)  # on its own
    weak = {c.name: c for c in release.written_checks(_layers(perforated, thin), SOI)}
    assert not weak["anchor-survives"].passed


def test_release_judges_the_silicon_the_drc_merged(monkeypatch):
    """One merge of the silicon for the DRC and the release (issue 21): given the DRC's Report.silicon, the
    release checks merge only the anchor layer (theirs alone) and reach the same verdicts, details and all,
    as when they merge the written layers themselves; on the plate that comes free, the one that does not and
    the anchor that is lost."""
    from memsyn_cli.layout import drc

    p, hs = release.plate(200.0, SOI, SOI.min_line_um)
    perforated = p.difference(shapely.union_all(hs))
    thin = box(0, -300, 200, -300 + 2 * SOI.undercut_um + SOI.anchor_margin_um - 0.5)
    merge = drc.merge
    for layers in (_layers(perforated, box(0, -80, 200, 1)), _layers(p, box(0, -80, 200, 1)), _layers(perforated, thin)):
        report = drc.check(layers, drc.rules_for(SOI, 0.05), None)
        alone = release.written_checks(layers, SOI)
        merged: list[int] = []
        monkeypatch.setattr(drc, "merge", lambda polys: merged.append(len(polys)) or merge(polys))
        shared = release.written_checks(layers, SOI, report.silicon)
        monkeypatch.setattr(drc, "merge", merge)
        assert merged == [1]  # the anchor layer's one polygon: the silicon is the DRC's
        assert shared == alone
    assert not alone[1].passed and shared[1].name == "anchor-survives"


def test_soi_variant_of_an_example_releases_and_passes_the_drc(tmp_path):
    """The four-bar function generator on SOI (25 µm device layer) with 30 µm links: the links get
    release holes, the ground link an anchor that survives the undercut, and the mask passes the DRC."""
    import yaml

    raw = yaml.safe_load(open("specs/fourbar_function.yaml"))
    raw.update(name="ff-soi", process={"etch": "soi", "depth_um": 25})
    raw.setdefault("layout", {})["link_width_um"] = 30
    from tests.conftest import design

    d = design(raw)  # one build per session, shared with tests/test_actuator.py
    assert d.passed, [c for c in d.checks if not c.passed]
    names = {c.name for c in d.checks}
    assert {"release-free", "anchor-survives", "drc-width", "drc-connectivity"} <= names
    holes = sum(len(p.holes) for p in d.layout.layers["device"].polygons if p.tag.startswith("link:"))
    assert holes > 20
    # end to end: every release hole is a hole of the written device and is etched (on the printing
    # layer); the GDS read back (keyholes) passes the DRC and the release checks
    from shapely.geometry import Polygon

    from memsyn_cli.export.files import write_design_folder
    from memsyn_cli.layout import drc

    L = d.layout.layers
    rel = shapely.union_all([Polygon(p.exterior, p.holes) for p in L["release"].polygons])
    dev_holes = shapely.union_all([Polygon(h) for p in L["device"].polygons for h in p.holes])
    si = shapely.union_all([Polygon(p.exterior, p.holes) for n in ("device", "anchor") for p in L[n].polygons])
    merged_holes = shapely.union_all([Polygon(h) for g in getattr(si, "geoms", [si]) for h in g.interiors])
    etched = shapely.union_all([Polygon(p.exterior, p.holes) for p in L["etch"].polygons])
    # (judged on the merged silicon's holes: a hole is the same whichever written polygon holds it)
    assert rel.difference(merged_holes).area < 1e-6 and dev_holes.difference(rel).area < 1e-6
    assert rel.difference(etched).area < 1e-6
    spec = d.design_spec()
    folder = write_design_folder(d, tmp_path, ["json", "gds"])
    lmap = {k: (v.layer, v.datatype) for k, v in spec.layout.layers.items()}
    back = drc.layers_of_gds(folder / "mask.gds", lmap)
    assert sum(len(h) for _, h, _ in back["device"]) == holes  # the keyholes are holes again
    report = drc.check(back, drc.rules_for(spec.process, spec.layout.arc_tolerance_um))
    assert report.passed, report.violations[:5]
    assert all(c.passed for c in release.written_checks(back, spec.process))
    try:  # and KLayout's width/space on the merged silicon, and every rule of verify, with the verify extra
        import klayout.db  # noqa: F401

        from memsyn_cli.commands import verify
        from tests.common import klayout_width_space
    except ImportError:
        return
    rules = drc.rules_for(spec.process, spec.layout.arc_tolerance_um)
    kl = klayout_width_space(folder / "mask.gds", [lmap["device"], lmap["anchor"]], rules.min_line_um,
                             rules.min_trench_um, rules.grace_um)
    assert kl == {"bodies": 1, "width": [], "space": []}
    assert verify.run(folder) == 0
