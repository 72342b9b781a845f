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


def test_soi_variant_of_an_example_releases_and_passes_the_drc():
    """The four-bar function generator on SOI (25 µm device layer) with 30 µm links: the links get
    release holes, the ground link an anchor that survives the undercut, and the mask passes the DRC."""
    import yaml

    from memsyn_cli.pipeline import run
    from memsyn_cli.spec.design import DesignSpec

    raw = yaml.safe_load(open("specs/fourbar_function.yaml"))
    raw.update(name="ff-soi", process={"etch": "soi", "depth_um": 25})
    raw.setdefault("layout", {})["link_width_um"] = 30
    d = run(DesignSpec.model_validate(raw))
    assert d.passed, [c for c in d.checks if not c.passed]
    names = {c.name for c in d.checks}
    assert {"release-free", "anchor-survives", "drc-width", "drc-connectivity"} <= names
    holes = sum(len(p.holes) for p in d.layout.layers["device"].polygons if p.tag.startswith("link:"))
    assert holes > 20
