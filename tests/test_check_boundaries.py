"""Every design check at its boundary (issue 21 item 10): an input at 0.95x of the check's limit fails it,
one at 1.05x passes (89° and 90° for the corner rule, 4000 and 4001 vertices for the GDS boundary). Each
test goes red when its check is forced to pass or its limit is moved (a survivor of the mutation audit):
the limits are the checks' own constants and rules, the inputs are built here by hand, so that what
decides pass or fail is the geometry at the limit and nothing else.

DRC rules on hand-drawn polygons (memsyn_cli.layout.drc.check); the drawing's own checks
(memsyn_cli.layout.build: trench-clearance, min-line, hinge-fit, link-body) on hand-made bodies or on
a synthesised four-bar whose hinges are changed; the hinge checks (memsyn_cli.hinges.substitute.checks)
and the transmission angle (memsyn_cli.kinematics.checks) on that design's hinges and analysis with one
field moved across the limit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely
import yaml
from shapely.geometry import Polygon, box

from memsyn_cli.layout import drc
from tests.common import fourbar_spec

# limits of distinct sizes, so that a rule cannot pass for another rule's limit
RULES = drc.Rules(min_line_um=2.0, min_trench_um=4.0, grace_um=1e-3, depth_um=20.0, max_aspect=10.0,
                  min_area_um2=100.0, min_hole_um2=64.0)
BELOW, ABOVE = 0.95, 1.05


def _item(p: Polygon):
    p = shapely.geometry.polygon.orient(p)
    return np.asarray(p.exterior.coords)[:-1], [np.asarray(r.coords)[:-1] for r in p.interiors], ""


def _hits(rule: str, *polys, rules=RULES) -> list:
    return [v for v in drc.check({"device": [_item(p) for p in polys]}, rules, None).violations if v.rule == rule]


# ---------------------------------------------------------------- DRC (memsyn_cli/layout/drc.py)

@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_drc_space_at_its_limit(f):
    """Two bodies a trench of f x min_trench apart: a space violation below the limit, none above it."""
    gap = f * RULES.min_trench_um
    hits = _hits("space", box(0, 0, 50, 30), box(50 + gap, 0, 100, 30))
    assert bool(hits) == (f < 1)
    if hits:
        assert hits[0].value == pytest.approx(gap) and hits[0].limit == RULES.min_trench_um


@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_drc_min_area_at_its_limit(f):
    """A square body of f x min_area (its side well over the minimum line: only the area rule decides), its side on
    the 1 nm grid as every mask is (the DRC judges the merged silicon on it: drc.on_grid)."""
    side = round(math.sqrt(f * RULES.min_area_um2), 3)
    hits = _hits("min-area", box(0, 0, side, side))
    assert bool(hits) == (f < 1)
    if hits:
        assert hits[0].value == pytest.approx(side * side)


@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_drc_min_hole_at_its_limit(f):
    """A square hole of f x min_hole in a plate (its side well over the minimum trench), on the 1 nm grid."""
    side = round(math.sqrt(f * RULES.min_hole_um2), 3)
    plate = box(-40, -40, 40, 40).difference(box(0, 0, side, side))
    hits = _hits("min-hole", plate)
    assert bool(hits) == (f < 1)
    if hits:
        assert hits[0].value == pytest.approx(side * side)


def _parallelogram(angle_deg: float, side: float = 100.0) -> Polygon:
    """Its vertices on the 1 nm grid, as every mask's are (the DRC judges the merged silicon on it)."""
    a = math.radians(angle_deg)
    c, d = round(side * math.cos(a), 3), round(side * math.sin(a), 3)
    return Polygon([(0, 0), (side, 0), (side + c, d), (c, d)])


def _corner_deg(angle_deg: float, side: float = 100.0) -> float:
    """The acute corner of `_parallelogram` as drawn (its rounded vertices)."""
    a = math.radians(angle_deg)
    return math.degrees(math.atan2(round(side * math.sin(a), 3), round(side * math.cos(a), 3)))


def test_drc_acute_angle_89_fails_90_passes():
    """A parallelogram of 89° (and 91°) corners has two acute silicon corners, a rectangle's 90° corners are
    none; cut out of a plate as a hole, its two 89° corners are acute trench corners."""
    hits = _hits("acute-angle", _parallelogram(89.0))
    assert len(hits) == 2 and all(v.value == pytest.approx(_corner_deg(89.0)) and v.detail == "silicon corner"
                                  for v in hits)
    assert not _hits("acute-angle", _parallelogram(90.0))
    holed = box(-300, -300, 400, 400).difference(_parallelogram(89.0))
    trench = _hits("acute-angle", holed)
    assert len(trench) == 2 and all(v.detail == "trench corner" for v in trench)


def _ngon(n: int, radius: float = 5000.0) -> Polygon:
    t = 2 * math.pi * np.arange(n) / n
    return Polygon(np.c_[radius * np.cos(t), radius * np.sin(t)])


def test_drc_vertices_4000_passes_4001_fails():
    """A GDS boundary may hold 4000 vertices (drc.MAX_VERTICES), not one more."""
    assert drc.MAX_VERTICES == 4000
    assert not _hits("vertices", _ngon(4000))
    hits = _hits("vertices", _ngon(4001))
    assert len(hits) == 1 and hits[0].value == 4001 and hits[0].limit == 4000


def test_drc_vertices_of_a_layout_are_the_boundaries_the_writers_make(monkeypatch):
    """A layout's polygon (design.json) is judged as the GDS/DXF writers write it (`written=True`): a
    9000-gon is written as boundaries of at most 4000 (memsyn_cli.export.rings, the one splitter), so it
    passes; with the writers' limit moved to 8000 its boundaries are over 4000 and the rule sees it."""
    from memsyn_cli.export import rings

    layers = {"device": [_item(_ngon(9000))]}
    vertices = lambda: [v for v in drc.check(layers, RULES, None, written=True).violations if v.rule == "vertices"]  # noqa: E731
    assert not vertices()
    monkeypatch.setattr(rings, "MAX_POINTS", 8000)
    (hit,) = vertices()
    assert 4500 <= hit.value <= 8000 and hit.limit == 4000


# ---------------------------------------------------------------- the drawing (memsyn_cli/layout/build.py)

G, TOL, W = 5.0, 0.05, 3.0  # trench, arc tolerance, minimum line of the hand-made bodies


@pytest.mark.parametrize("f", [BELOW, ABOVE, 1 - TOL / 2 / (G - 2 * TOL), 1 + TOL / 2 / (G - 2 * TOL)])
def test_trench_clearance_at_its_limit(f):
    """Two bodies f x (trench - 2 tol) apart: `_clearance` allows each polygonised arc its chord tolerance."""
    from memsyn_cli.layout.build import _clearance

    limit = G - 2 * TOL
    (c,) = _clearance({"a": box(0, 0, 40, 40), "b": box(40 + f * limit, 0, 80, 40)}, {}, {}, G, TOL)
    assert c.name == "trench-clearance" and c.passed == (f > 1)
    assert f"{f * limit:.2f} µm (a–b)" in c.detail


@pytest.mark.parametrize("f", [BELOW, ABOVE, (W - 5 * TOL) / (W - 4 * TOL - 2e-3), (W - 4 * TOL) / (W - 4 * TOL - 2e-3)])
def test_min_line_at_its_limit(f):
    """Two pads joined by a neck f x (the minimum line less the chord tolerance and 1 nm on either side,
    4 tol + 2 nm) wide: below it the neck does not survive erosion by half of that."""
    from memsyn_cli.layout.build import _min_line

    neck = f * (W - 4 * TOL - 2e-3)
    body = shapely.union_all([box(0, 0, 30, 30), box(30, 15 - neck / 2, 80, 15 + neck / 2), box(80, 0, 110, 30)])
    c = _min_line({"link": body, "other": box(0, 50, 30, 80)}, {}, W, TOL)
    assert c.name == "min-line" and c.passed == (f > 1)
    assert c.detail == (f"narrower than the {W:g} µm minimum line somewhere: link" if f < 1 else
                        f"every body and beam is at least {W:g} µm wide")
    two = _min_line({"a": body, "b": body}, {}, W, TOL).detail
    assert two == (f"narrower than the {W:g} µm minimum line somewhere: a, b" if f < 1 else
                   f"every body and beam is at least {W:g} µm wide")


@pytest.fixture(scope="module")
def fourbar():
    """The plain four-bar function generator (tests/common.py), synthesised once, validation off."""
    from memsyn_cli import api
    from memsyn_cli.mechanics.materials import resolve

    design = api.synthesize(yaml.safe_load(fourbar_spec("boundaries")))
    spec = api.spec_from_dict(design.spec)
    assert design.scale == 1.0 and all(c.passed for c in design.checks)
    return design, spec, resolve(spec.material)


def _draw(prb, hinges, spec):
    from memsyn_cli.layout import build

    p = spec.process
    return build.draw(prb, hinges, spec.layout.arc_tolerance_um, p.trench_um, p.min_line_um, p)


def _profiles_collide(h, rotation_deg: float, tol: float) -> bool:
    """Independently of the defects `geometry.build` lists: do the pin and the concave profile drawn for
    ±rotation overlap when the socket link is turned by ±rotation about the joint?"""
    import shapely.affinity

    from memsyn_cli.hinges import geometry

    p = geometry.build(h, math.radians(rotation_deg), tol)
    return any(shapely.affinity.rotate(p.socket_side, s * rotation_deg, origin=h.joint_xy_um).intersection(p.pin_side).area
               > 1e-6 for s in (1, -1))


@pytest.fixture(scope="module")
def largest_rotation(fourbar):
    """The first hinge's largest rotation before its profiles collide, by bisection on the drawn parts,
    between its own required rotation and (a degree short of) the one at which the concave profile's
    window about the pin arm closes, π - asin((arm_half + g)/(rp + g)), arm_half = min(rp, pad)/2
    (memsyn_cli.hinges.geometry.build)."""
    design, spec, _ = fourbar
    h, tol = design.hinges[0], spec.layout.arc_tolerance_um
    arm_half = min(h.pin_radius_um, h.pad_width_um) / 2
    closed = 180.0 - math.degrees(math.asin((arm_half + h.gap_um) / (h.pin_radius_um + h.gap_um)))
    lo, hi = h.required_range_deg, closed - 1.0
    assert not _profiles_collide(h, lo, tol) and _profiles_collide(h, hi, tol)
    while hi - lo > 0.05:
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if _profiles_collide(h, mid, tol) else (mid, hi)
    return lo


@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_hinge_fit_at_the_largest_rotation_its_profiles_allow(f, fourbar, largest_rotation):
    """The first hinge asked to turn f x the largest rotation its pin and concave profile allow: the
    drawing's hinge-fit check fails above it (naming the collision), passes below, the others unchanged."""
    design, spec, _ = fourbar
    h = design.hinges[0]
    moved = h.model_copy(update={"required_range_deg": f * largest_rotation})
    fits = {c.location: c for c in _draw(design.drawn_prb, [moved, *design.hinges[1:]], spec).checks if c.name == "hinge-fit"}
    assert set(fits) == {x.joint for x in design.hinges}
    assert fits[h.joint].passed == (f < 1), fits[h.joint].detail
    assert all(fits[x.joint].passed for x in design.hinges[1:])
    if f > 1:
        assert "collide" in fits[h.joint].detail


def test_link_body_fails_when_the_trenches_cut_a_link(fourbar):
    """The same hinges (sized scale-free) on the four-bar drawn at half size: the 150 µm input link is
    shorter than the trenches around its two hinges leave room for, and only it is cut; at full size
    no link is. The body kept is its largest piece."""
    from memsyn_cli.hinges import substitute
    from shapely.geometry import MultiPolygon

    design, spec, mat = fourbar
    sizes = substitute.size(design.drawn_prb, mat, spec.process, spec.hinges, spec.layout)
    for scale, cut in ((1.0, set()), (0.5, {"input"})):
        prb = design.drawn_prb.scaled(scale)
        drawn = _draw(prb, substitute.place(prb, sizes, mat, spec.process), spec)
        failed = [c for c in drawn.checks if c.name == "link-body"]
        assert {c.location for c in failed} == cut and not any(c.passed for c in failed)
        assert all(not isinstance(b, MultiPolygon) for b in drawn.bodies.values())


# ---------------------------------------------------------------- the hinges (memsyn_cli/hinges/substitute.py)

def _hinge_check(fourbar, name, **update):
    from memsyn_cli.hinges import substitute

    design, spec, mat = fourbar
    hinges = [design.hinges[0].model_copy(update=update), *design.hinges[1:]]
    got = [c for c in substitute.checks(hinges, mat, design.drawn_prb, spec.hinges) if c.name == name]
    assert len(got) == len(hinges) and all(c.passed for c in got[1:])
    return got[0]


@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_hinge_elastic_centre_at_its_tolerance(f, fourbar):
    from memsyn_cli.hinges.substitute import CENTRE_TOL_UM

    c = _hinge_check(fourbar, "hinge-elastic-centre", offset_um=f * CENTRE_TOL_UM)
    assert c.passed == (f < 1) and c.location == fourbar[0].hinges[0].joint


@pytest.mark.parametrize("f", [BELOW, ABOVE, 1.0, 1 + 5e-10, 1 + 2e-9])
def test_hinge_range_at_the_strain_limit(f, fourbar):
    """The joint asked to turn f x the rotation its beam allows at the material's strain limit (the sizing
    puts it a hair, 1e-9, inside: the check allows that much); what the check says."""
    h = fourbar[0].hinges[0]
    mat = fourbar[2]
    c = _hinge_check(fourbar, "hinge-range", required_range_deg=f * h.allowable_range_deg)
    assert c.passed == (f < 1 + 1e-9)
    assert c.detail == (f"joint {h.joint} must turn ±{f * h.allowable_range_deg:.1f}° (motion × margin); the beam "
                        f"(R {h.beam.radius_um:.1f} µm, w {h.beam.width_um:.1f} µm) allows ±{h.allowable_range_deg:.1f}° "
                        f"at strain {mat.strain_limit:.2%}; peak strain {h.peak_strain_at_required:.3%}")


def test_hinge_checks_pass_at_exactly_their_limits(fourbar):
    """An elastic centre exactly CENTRE_TOL_UM off and a drift of exactly its fraction of the shorter link pass."""
    from memsyn_cli.hinges.substitute import CENTRE_TOL_UM

    design, spec, _ = fourbar
    h = design.hinges[0]
    shortest = min(design.drawn_prb.links[n].length_um for n in h.beam_link)
    assert _hinge_check(fourbar, "hinge-elastic-centre", offset_um=CENTRE_TOL_UM).passed
    c = _hinge_check(fourbar, "hinge-drift", drift_um=spec.hinges.max_drift_fraction * shortest)
    assert c.passed and f"{spec.hinges.max_drift_fraction:.1%} of its shorter link" in c.detail


# ---------------------------------------------------------------- kinematics (memsyn_cli/kinematics/analysis.py)

@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_transmission_angle_at_its_limit(f):
    from memsyn_cli.kinematics.analysis import Analysis, checks

    an = Analysis(lengths={}, grashof_class="crank-rocker", input_full_rotation=True, input_limits_deg=[None, None],
                  branches=["open"], circuits=[0], direction=1, circuit_defect=False, branch_defect=False,
                  order_defect=False, tracked=True, tracking_error_um=0.0, transmission_min_deg=f * 40.0,
                  joint_rotation_deg={}, input_swing_deg=None)
    (c,) = [c for c in checks(an, min_transmission_deg=40.0) if c.name == "transmission-angle"]
    assert c.passed == (f > 1)
    assert all(c.passed for c in checks(an, 40.0) if c.name != "transmission-angle")


# ---------------------------------------------------------------- what the checks say (survivors of `make mutation`)

@pytest.mark.parametrize("n, more", [(2, ""), (5, ""), (6, "; and 1 more"), (7, "; and 2 more")])
def test_drc_checks_name_each_violation_and_count_the_rest(n, more):
    """drc.checks: one check per rule that ran; a failed one lists its first five violations (Violation.line,
    joined by '; ') and counts the others; a passed one says what was checked (its rule's text)."""
    squares = [box(30 * k, 0, 30 * k + 2, 2) for k in range(n)]  # bodies of 4 µm² < min_area 100 µm²
    rep = drc.check({"device": [_item(p) for p in squares]}, RULES, None)
    by = {c.name: c for c in drc.checks(rep)}
    assert set(by) == {f"drc-{r}" for r in rep.checked}
    area = [v for v in rep.violations if v.rule == "min-area"]
    assert len(area) == n and by["drc-min-area"].passed is False
    assert by["drc-min-area"].detail == "; ".join(v.line() for v in area[:5]) + more
    assert by["drc-grid"].passed is True and by["drc-grid"].detail == "every vertex on the 1 nm grid"
    assert by["drc-acute-angle"].detail == "no corner under 90°"


def _unit(deg: float) -> np.ndarray:
    return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])


@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_joint_angle_at_its_limit(f, fourbar, monkeypatch):
    """Two links meeting at f x MIN_JOINT_ANGLE_DEG at every joint: below it they lie on each other."""
    from memsyn_cli.hinges import substitute

    a = f * substitute.MIN_JOINT_ANGLE_DEG
    monkeypatch.setattr(substitute, "_directions", lambda prb, j: (_unit(0.0), _unit(a)))
    design, spec, mat = fourbar
    got = [c for c in substitute.checks(design.hinges, mat, design.drawn_prb, spec.hinges) if c.name == "joint-angle"]
    assert [c.location for c in got] == [h.joint for h in design.hinges]
    for c, h in zip(got, design.hinges):
        assert c.passed == (f > 1)
        said = c.detail.split(" meet at ")
        assert said[0] == f"links {h.beam_link[0]} and {h.beam_link[1]}" and said[1].endswith(f"° at joint {h.joint} "
                                                                                            "(below 5° they lie on each other: no hinge fits between them)")
        assert float(said[1].split("°")[0]) == pytest.approx(a, abs=0.051)


def test_joint_angle_at_exactly_its_limit_passes(fourbar, monkeypatch):
    """At the limit itself (links at right angles, 90° exactly, and the limit set to 90°) the check passes."""
    from memsyn_cli.hinges import substitute

    monkeypatch.setattr(substitute, "_directions", lambda prb, j: (np.array([1.0, 0.0]), np.array([0.0, 1.0])))
    monkeypatch.setattr(substitute, "MIN_JOINT_ANGLE_DEG", 90.0)
    design, spec, mat = fourbar
    got = [c for c in substitute.checks(design.hinges, mat, design.drawn_prb, spec.hinges) if c.name == "joint-angle"]
    assert got and all(c.passed for c in got)


@pytest.mark.parametrize("f", [BELOW, ABOVE])
def test_hinge_drift_at_its_limit(f, fourbar):
    """The first hinge's pole drifting f x (max_drift_fraction x its shorter link) from its elastic centre."""
    design, spec, _ = fourbar
    h = design.hinges[0]
    shortest = min(design.drawn_prb.links[n].length_um for n in h.beam_link)
    c = _hinge_check(fourbar, "hinge-drift", drift_um=f * spec.hinges.max_drift_fraction * shortest)
    assert c.passed == (f < 1) and c.location == h.joint
    assert f"drifts {f * spec.hinges.max_drift_fraction * shortest:.2f} µm" in c.detail


@pytest.mark.parametrize("sign, angle, ok", [(1.0, 0.0, False), (-1.0, 180.0, True)])
def test_joint_angle_survives_a_dot_product_rounded_past_one(sign, angle, ok, fourbar, monkeypatch):
    """Two links' unit directions whose dot product rounds just past ±1 (folded or straight links): the
    joint angle is 0° (fails: the links lie on each other) or 180° (passes), not a math domain error."""
    from memsyn_cli.hinges import substitute

    monkeypatch.setattr(substitute, "_directions", lambda prb, j: (np.array([1.0, 0.0]), np.array([sign * (1 + 4e-16), 0.0])))
    design, spec, mat = fourbar
    got = [c for c in substitute.checks(design.hinges, mat, design.drawn_prb, spec.hinges) if c.name == "joint-angle"]
    assert all(c.passed == ok and f"meet at {angle:.1f}°" in c.detail for c in got)


def _layout(polys, bbox=(0.0, 0.0, 10.0, 10.0)):
    from memsyn_cli.layout.model import LayerData, Layout

    return Layout(layers={"device": LayerData(layer=1, polygons=polys)}, bbox_um=bbox)


def test_layout_valid_names_each_invalid_polygon():
    """layout-valid: a bow-tie (self-intersecting) and a plate whose hole crosses its outline are invalid,
    named by tag or, untagged, by index; valid polygons say how many there are."""
    from memsyn_cli.layout.build import validity
    from memsyn_cli.layout.model import PolygonData

    square = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
    ok = [PolygonData(square, [], "link:a"), PolygonData(square, [[(2.0, 2.0), (4.0, 2.0), (4.0, 4.0)]], "")]
    c = validity(_layout(ok))
    assert c.name == "layout-valid" and c.passed is True
    assert c.detail == "2 polygons, all valid on the 1 nm grid"
    bow = PolygonData([(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)], [], "link:bow")
    crossing = PolygonData(square, [[(5.0, 5.0), (15.0, 5.0), (15.0, 7.0), (5.0, 7.0)]], "")
    c = validity(_layout([ok[0], bow, crossing]))
    assert c.name == "layout-valid" and c.passed is False
    assert c.detail == "invalid polygons after snapping to the 1 nm grid: device/link:bow, device/2"


@pytest.mark.parametrize("f, ok", [(1.0, True), (1.0 + 1e-12, False)])
def test_layout_valid_at_the_gds_coordinate_limit(f, ok):
    """A device reaching GDSII's ±(2³¹ - 1) nm passes; a hair beyond it fails, saying so."""
    from memsyn_cli.export.files import GDS_LIMIT_UM
    from memsyn_cli.layout.build import validity
    from memsyn_cli.layout.model import PolygonData

    c = validity(_layout([PolygonData([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], [], "")],
                         bbox=(-f * GDS_LIMIT_UM, 0.0, 10.0, 10.0)))
    assert c.name == "layout-valid" and c.passed is ok
    if not ok:
        assert c.detail.startswith("the device spans (") and c.detail.endswith(f"beyond GDSII's ±{GDS_LIMIT_UM:g} µm")


def test_drc_pinches_are_width_notch_and_space_at_the_point():
    """Where outlines pass through one point no edge pair faces across it: a hole touching its plate's
    outline is a pinch of the silicon (width 0) and of the trench (notch 0), two bodies touching at a
    corner are a space of 0, each located at the point, with its limit and its words."""
    plate = Polygon([(0, 0), (40, 0), (40, 40), (20, 40), (0, 40)], [[(20, 40), (10, 20), (30, 20)]])
    rep = drc.check({"device": [_item(plate), _item(box(100, 0, 101, 30))]}, RULES, None)  # and a 1 µm bar
    assert 1.0 in [v.value for v in rep.violations if v.rule == "width" and not v.detail]  # kept beside the pinch
    got = [(v.rule, v.value, v.limit, v.x, v.y, v.detail) for v in rep.violations if "point" in v.detail]
    assert got == [("width", 0.0, RULES.min_line_um, 20.0, 40.0, "pinch: the silicon narrows to a point"),
                   ("notch", 0.0, RULES.min_trench_um, 20.0, 40.0, "pinch: the trench narrows to a point")]
    got = [(v.rule, v.value, v.limit, v.x, v.y, v.detail) for v in
           drc.check({"device": [_item(box(0, 0, 10, 10)), _item(box(10, 10, 20, 20))]}, RULES, None).violations
           if "point" in v.detail]
    assert got == [("space", 0.0, RULES.min_trench_um, 10.0, 10.0, "two bodies touch at a point")]


def test_drc_rules_of_a_process():
    """drc.rules_for: the process's line and trench, the grace (chord tolerance + 1 nm), areas of the
    square of (line or trench - grace), the etch's depth and aspect ratio (DRIE's default 10)."""
    from memsyn_cli.spec.material import ProcessSpec

    p = ProcessSpec(etch="drie", depth_um=60.0, min_line_um=4.0)
    r = drc.rules_for(p, 0.02)
    assert (r.min_line_um, r.depth_um, r.max_aspect, r.device_trench_um) == (4.0, 60.0, 10.0, 6.0)
    # the mask's trench is the one that etches to depth / aspect (6 µm) at the low corner (bias - tolerance per edge)
    assert r.min_trench_um + 2 * (r.bias_um - r.bias_tol_um) == pytest.approx(60.0 / 10.0, abs=1e-12)
    assert r.min_trench_um < 6.0 and r.anchor_clear_um == r.min_trench_um
    assert r.grace_um == pytest.approx(0.021, abs=1e-15)
    assert r.min_area_um2 == pytest.approx((4.0 - 0.021) ** 2, rel=1e-15)
    assert r.min_hole_um2 == pytest.approx((r.min_trench_um - 0.021) ** 2, rel=1e-15)
    assert (r.max_vertices, r.grid_um) == (4000, 1e-3)


@pytest.mark.parametrize("field, value, what", [("hinges.width_um", 3.1, "minimum line"),
                                                ("layout.link_width_um", 2.5, "minimum line"),
                                                ("hinges.gap_um", 4.5, "minimum trench")])
def test_features_below_the_process_are_bad_input_naming_the_field(field, value, what, fourbar):
    """A beam, link or trench narrower than the process etches (3 µm line, 5 µm trench on this DRIE) is an
    InputError naming the spec field; at the process's own value it is not. A line is judged at the high etch
    corner, where it loses the tolerance (0.1 µm) more on each edge: a 3.1 µm beam on a 3 µm process is refused."""
    from memsyn_cli.errors import InputError
    from memsyn_cli.hinges import substitute

    design, spec, mat = fourbar
    section, key = field.split(".")
    p = spec.process
    limit = {"minimum line": p.min_line_um + 2 * p.bias_tol_um, "minimum trench": p.trench_um}[what]

    def sized(v):
        hs = spec.hinges.model_copy(update={key: v}) if section == "hinges" else spec.hinges
        ls = spec.layout.model_copy(update={key: v}) if section == "layout" else spec.layout
        return substitute.size(design.drawn_prb, mat, spec.process, hs, ls)

    with pytest.raises(InputError) as err:
        sized(value)
    assert err.value.field == field
    assert err.value.message.startswith(f"{value:g} µm is below the process's {what}")
    assert err.value.message.endswith(f"at least {limit:g} µm")
    assert sized(limit)  # at the limit: sized


def test_drc_acute_angle_is_located_at_its_corner():
    """Each acute corner is reported at its vertex (a parallelogram's two 89° corners, moved off the origin)."""
    import shapely.affinity

    hits = _hits("acute-angle", shapely.affinity.translate(_parallelogram(89.0, side=50.0), 7.0, 3.0))
    corners = {(round(v.x, 6), round(v.y, 6)) for v in hits}
    assert corners == {(7.0, 3.0), (round(7.0 + 50.0 + round(50.0 * math.cos(math.radians(89.0)), 3), 6),
                                    round(3.0 + round(50.0 * math.sin(math.radians(89.0)), 3), 6))}
