"""Multi-beam hinges (issue 19): a remote-centre pair of leaves, drawn on one layer, against independent
values: a closed form for two straight leaves in parallel, the exact elastica for the large-rotation
pole, the plane-stress continuum of the drawn polygons, and the drawn layout judged by shapely and
both DRC engines.

Closed form of a straight leaf (Euler–Bernoulli with shear): at its midpoint m, in its own axes (e along
it, e⊥ across), the end's stiffness is diagonal: axial EA/L, transverse 1/(L³/(12EI) + χL/(GA)), rotation
EI/L. The second body's motion (u, θ) at a point P moves the leaf's end frame at m by u + θ ẑ×(m − P),
so the pair's stiffness at P is Σ Tᵢᵀ diag(kₐ, kₜ, k_r) Tᵢ with Tᵢ = [[eᵢᵀ, eᵢ·(ẑ×(mᵢ − P))],
[eᵢ⊥ᵀ, eᵢ⊥·(ẑ×(mᵢ − P))], [0, 0, 1]].
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from memsyn_cli import api
from memsyn_cli.errors import InputError
from memsyn_cli.hinges import substitute
from memsyn_cli.hinges.model import ArcBeam, Hinge
from memsyn_cli.layout import build
from memsyn_cli.mechanics import beam as B
from memsyn_cli.mechanics import linear, parallel
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.material import MaterialSpec

W, D = 3.0, 50.0
ISO = resolve(MaterialSpec(E_GPa=169.0, nu=0.22))
FORCE_UN = 100.0  # the stated joint force of the drift comparison


@pytest.fixture(scope="module")
def design():
    """specs/function_log10.yaml at a fixed 12× with joints L and M multi-beam (D and E arcs)."""
    import yaml

    with open("specs/function_log10.yaml") as f:
        d = yaml.safe_load(f)
    d["layout"]["scale"] = 12
    d.pop("design", None)  # the example's die ceiling (2.6 mm) is for its own search, not this 12x drawing
    d["hinges"] = {"joint_types": {"L": "multi-beam", "M": "multi-beam"}}
    d["validation"] = {"enabled": False}
    return api.synthesize(d)


def _multi(design):
    return [h for h in design.hinges if h.type == "multi-beam"]


def _leaf_stiffness_at(P, A, Bp, mat):
    """The closed form of the module docstring for one straight leaf from A to Bp."""
    A, Bp, P = (np.asarray(v, float) for v in (A, Bp, P))
    L = float(np.hypot(*(Bp - A)))
    e = (Bp - A) / L
    ep = np.array([-e[1], e[0]])
    m = (A + Bp) / 2
    EI, EA, GA = mat.E_MPa * D * W**3 / 12, mat.E_MPa * D * W, mat.G_MPa * D * W
    k = np.diag([EA / L, 1.0 / (L**3 / (12 * EI) + 1.2 * L / GA), EI / L])
    rot = np.array([-(m - P)[1], (m - P)[0]])  # ẑ × (m − P)
    T = np.array([[e[0], e[1], e @ rot], [ep[0], ep[1], ep @ rot], [0.0, 0.0, 1.0]])
    return T.T @ k @ T


def test_two_straight_leaves_against_the_closed_form():
    """mechanics.parallel of two straight leaves on rays ±45° from the origin (r 20…320 µm): combined
    stiffness, centre and translational stiffness equal the closed form to 1e-9."""
    ends = [(20 * np.array([math.sin(a), math.cos(a)]), 320 * np.array([math.sin(a), math.cos(a)]))
            for a in (math.pi / 4, -math.pi / 4)]
    beams = [B.straight(a, b, W, D, ISO) for a, b in ends]
    got = parallel.analyse(beams, (0.0, 0.0))
    K = sum(_leaf_stiffness_at((0.0, 0.0), a, b, ISO) for a, b in ends)
    C = np.linalg.inv(K)
    centre = np.array([-C[1, 2], C[0, 2]]) / C[2, 2]  # where a couple turns the body about (no translation)
    assert np.allclose(got.centre, centre, atol=1e-9 * 320)
    Kc = sum(_leaf_stiffness_at(centre, a, b, ISO) for a, b in ends)
    Cc = np.linalg.inv(Kc)
    assert got.rotational_stiffness == pytest.approx(1 / Cc[2, 2], rel=1e-9)
    assert np.allclose(got.translational_stiffness, np.sort(1 / np.linalg.eigvalsh(Cc[:2, :2])), rtol=1e-9)
    # the leaves' axial stiffness holds the centre: softest way 2 EA/L sin²45° = EA/L, to the bending terms
    assert got.translational_stiffness[0] == pytest.approx(ISO.E_MPa * D * W / 300, rel=0.01)


def test_the_large_rotation_pole_of_one_arc_is_the_elastica():
    """parallel.exact_pole (the co-rotational frame model, body free) of a single arc under a pure couple
    is the exact elastica's pole (memsyn_cli.mechanics.elastica, inextensible) to 0.05 µm at ±30°."""
    from memsyn_cli.mechanics import elastica, poles

    arc = B.arc((0.0, 0.0), 80.0, -90.0, 180.0, W, D, ISO)
    C = B.elastic_center(arc)
    for th in (math.radians(30), -math.radians(30)):
        ex = elastica.pure_couple(arc, [th * B.rotational_stiffness(arc)])
        exact = poles.finite_pole(arc.end, ex.displacement[0], float(ex.rotation[0]))
        got = parallel.exact_pole([arc], C, th)
        assert math.dist(got, exact) <= 0.05


def test_the_drawn_leaves_against_the_continuum(design):
    """Each multi-beam hinge as drawn (every leaf and its pads a plane-stress continuum, the hub and
    frame rigid): rotational stiffness within 4 % of the beam model's (the continuum is softer by the pads'
    elastic roots, which the clamped beam model leaves out: M −2.5/−2.8/−2.9 % and L −1.4/−1.5/−1.6 % at 2/3/4
    elements across), its centre within 0.5 µm of the joint, and its translational stiffness (the drift a joint force
    causes) within 8 % (M −6 %: the same roots)."""
    from memsyn_cli.validation import continuum as ct

    for h in _multi(design):
        lh, _ = ct.hinge_as_drawn(h, ISO.E_MPa, ISO.nu, D, across=2)
        assert lh.stiffness_uNum_per_rad == pytest.approx(h.rotational_stiffness_uNum_per_rad, rel=0.04)
        assert math.dist(lh.elastic_center_um, h.joint_xy_um) <= 0.5
        P = lh.compliance  # at the loaded pad's far end: carried to the continuum's own centre
        pad = _pad_point(h)
        Cc = linear.transfer(P, pad, lh.elastic_center_um)
        kt = np.sort(1 / np.linalg.eigvalsh(0.5 * (Cc[:2, :2] + Cc[:2, :2].T)))
        assert np.allclose(kt, h.translational_stiffness_uN_per_um, rtol=0.08)


def _pad_point(h):
    """Where continuum.hinge_as_drawn loads the hinge: the far end of its first beam's end pad."""
    b = h.beam
    e = math.radians(b.start_deg + b.sweep_deg)
    s = math.copysign(1.0, b.sweep_deg)
    end = np.asarray(b.center_um) + b.radius_um * np.array([math.cos(e), math.sin(e)])
    return end + (h.gap_um + h.pad_width_um) * s * np.array([-math.sin(e), math.cos(e)])


def _arc_of_stiffness(k: float) -> B.Beam:
    """A 180° arc, same width and depth, isotropic silicon, of rotational stiffness k: EI/(πR) = k."""
    EI = ISO.E_MPa * D * W**3 / 12
    return B.arc((0.0, 0.0), EI / (math.pi * k), -90.0, 180.0, W, D, ISO)


def test_drift_under_a_joint_force_against_the_arc_of_the_same_stiffness(design):
    """A 100 µN joint force the worst way moves a multi-beam hinge's centre less than a 180° arc of the same
    rotational stiffness (0.74× on today's log10 linkage at 12×, whose leaves are stiff: the arc of the same
    stiffness has R ≈ 5 µm, too small for its profiles; 0.12–0.20× on the softer leaves of the fixed-start
    linkage), and ~1e-3× as far as the arc memsyn draws at these joints (asserted below 1e-3). The leaves' k/k_t
    is ~0.78 w² whatever their length, an arc's ~R²/2: the gain grows as the hinge gets softer."""
    for h in _multi(design):
        drift = FORCE_UN / h.translational_stiffness_uN_per_um[0]
        arc = parallel.analyse([_arc_of_stiffness(h.rotational_stiffness_uNum_per_rad)], (0.0, 0.0))
        assert arc.rotational_stiffness == pytest.approx(h.rotational_stiffness_uNum_per_rad, rel=1e-9)
        assert drift / (FORCE_UN / arc.translational_stiffness[0]) < 0.9
        today = next(x for x in design.hinges if x.type == "arc")
        assert drift / (FORCE_UN / today.translational_stiffness_uN_per_um[0]) < 1e-3


def test_the_leaves_keep_the_centre_and_the_strain(design):
    """Each multi-beam hinge: centre of the drawn leaves on the joint (hinge-elastic-centre), strain at
    the range's ends at the limit (sized by it), two leaves 90° apart on the links' far side, no
    conjugate profiles."""
    mat = resolve("silicon")
    for h in _multi(design):
        assert len(h.beams) == 2 and not h.profiles
        beams = [B.arc(b.center_um, b.radius_um, b.start_deg, b.sweep_deg, b.width_um, D, mat) for b in h.beams]
        pa = parallel.analyse(beams, h.joint_xy_um)
        assert math.dist(pa.centre, h.joint_xy_um) <= 1e-6
        # sized at the low etch corner, whose beams are 2 × the tolerance wider (docs/etch.md): strain ∝ width
        w, tol = h.beam.width_um, _process(design).bias_tol_um
        assert pa.strain_per_rad * math.radians(h.required_range_deg) == pytest.approx(mat.strain_limit * w / (w + 2 * tol),
                                                                                     rel=1e-6)
        chords = [np.subtract(b.end, b.start) for b in beams]
        assert h.size_um == pytest.approx(float(np.hypot(*chords[0])), rel=1e-9)  # the leaf's length, not its arc's R
        cos = chords[0] @ chords[1] / np.linalg.norm(chords[0]) / np.linalg.norm(chords[1])
        assert math.degrees(math.acos(cos)) == pytest.approx(2 * substitute.LEAF_HALF_ANGLE_DEG, abs=0.5)
    checks = [c for c in design.checks if c.location in ("L", "M")]
    assert checks and all(c.passed for c in checks)


def test_drawn_one_body_no_crossing_drc_clean(design, tmp_path):
    """The mask: one silicon body; the leaves of a hinge neither cross nor nest (shapely); memsyn's DRC
    and KLayout's width/space find nothing."""
    assert design.passed, [c for c in design.checks if not c.passed]
    polys = design.layout.layers["device"].polygons
    assert isinstance(shapely.union_all([Polygon(p.exterior, p.holes) for p in polys]), Polygon)
    for h in _multi(design):
        mine = [Polygon(p.exterior, p.holes) for p in polys if p.tag in (f"beam:{h.joint}", f"beam:{h.joint}.2")]
        assert len(mine) == 2
        a, b = mine
        assert not a.intersects(b)
        assert not a.convex_hull.intersects(b) and not b.convex_hull.intersects(a)
    assert any(c.name.startswith("drc") for c in design.checks)
    pytest.importorskip("klayout.db")
    from memsyn_cli.export.files import write_design_folder
    from memsyn_cli.layout import drc
    from tests.common import klayout_width_space

    folder = write_design_folder(design, tmp_path, ["json", "gds"])
    rules = drc.rules_for(_process(design), design.spec["layout"]["arc_tolerance_um"])
    kl = klayout_width_space(folder / "mask.gds", [(1, 0), (2, 0)], rules.min_line_um, rules.min_trench_um, rules.grace_um)
    assert kl == {"bodies": 1, "width": [], "space": []}


def _process(design):
    from memsyn_cli.spec.material import ProcessSpec

    return ProcessSpec(**design.spec.get("process", {}))


def _moved(h: Hinge, update) -> Hinge:
    return h.model_copy(update={"extra_beams": [h.extra_beams[0].model_copy(update=update)]})


def _draw(design, hinges):
    p = _process(design)
    return build.draw(design.drawn_prb.scaled(design.scale), hinges, 0.05, p.trench_um, p.min_line_um, p)


def test_a_leaf_on_the_other_fails_the_clearance(design):
    """The second leaf laid beside the first, half a trench away: the clearance of the hinge's own beams
    fails and names the two beams of the joint (the drawn hinge's leaves pass)."""
    from memsyn_cli.hinges import geometry

    h = _multi(design)[0]
    near = _moved(h, {"center_um": h.beam.center_um, "start_deg": h.beam.start_deg,
                      "sweep_deg": h.beam.sweep_deg, "radius_um": h.beam.radius_um + h.beam.width_um + h.gap_um / 2})
    for hinge, ok in ((h, True), (near, False)):
        parts = {h.joint: geometry.build(hinge, math.radians(hinge.required_range_deg), 0.05)}
        c = build._clearance({}, parts, {h.joint: hinge}, h.gap_um, 0.05)[0]
        assert c.passed is ok
    assert f"beams 1 and 2 of joint {h.joint}" in c.detail


def test_a_thin_leaf_fails_the_min_line_by_name(design):
    """A second leaf narrower than the process's line: min-line fails naming that beam ("<joint>.2");
    the drawn design's own leaves pass (each beam judged alone: together they are two pieces)."""
    h = _multi(design)[0]
    thin = _moved(h, {"width_um": 1.0})
    d = _draw(design, [thin if x.joint == h.joint else x for x in design.hinges])
    c = next(c for c in d.checks if c.name == "min-line")
    assert not c.passed and f"beam {h.joint}.2" in c.detail and f"beam {h.joint}," not in c.detail + ","
    assert next(c for c in design.checks if c.name == "min-line").passed


def test_design_json_round_trip_and_old_hinges_read():
    """A multi-beam hinge survives JSON; a hinge record without type or extra_beams (old design.json) reads
    as a single arc with profiles."""
    arc = ArcBeam(center_um=(0, 0), radius_um=50, start_deg=0, sweep_deg=180, width_um=3)
    base = dict(joint="J", beam_link=("a", "b"), pin_link="a", socket_link="b", beam=arc, joint_xy_um=(0, 30),
                pin_radius_um=6, socket_thickness_um=6, pad_width_um=12, gap_um=5,
                center_of_elastic_weights_um=(0, 30), offset_um=0, rotational_stiffness_uNum_per_rad=1,
                required_range_deg=10, allowable_range_deg=20, peak_strain_at_required=0.001,
                peak_stress_MPa_at_required=1, drift_um=1, pole_um=(0, 30))
    old = Hinge.model_validate_json(Hinge(**base).model_dump_json(exclude={"type", "extra_beams"}))
    assert old.type == "arc" and old.beams == [arc] and old.profiles
    multi = Hinge(**{**base, "type": "multi-beam", "extra_beams": [arc.model_copy(update={"start_deg": 90})],
                     "pin_radius_um": 0, "socket_thickness_um": 0})
    back = Hinge.model_validate_json(multi.model_dump_json())
    assert back == multi and len(back.beams) == 2 and not back.profiles


def test_joint_types_names_real_joints(design):
    """hinges.joint_types naming a joint the linkage lacks is bad input naming the field; the loop's
    types include multi-beam."""
    from memsyn_cli.spec.hinge_design import HingeDesignSpec
    from memsyn_cli.spec.design import LayoutSpec

    assert "multi-beam" in substitute.HINGE_TYPES
    hs = HingeDesignSpec(joint_types={"Q": "multi-beam"})
    with pytest.raises(InputError) as e:
        substitute.size(design.drawn_prb, resolve("silicon"), _process(design), hs, LayoutSpec())
    assert e.value.field == "hinges.joint_types"


def test_the_closeup_names_the_type_and_numbers_every_beam(design):
    """preview.png's close-up of a multi-beam hinge says so and numbers each of its beams."""
    from memsyn_cli.export import preview

    zoomed = design.model_copy(update={"hinges": sorted(design.hinges, key=lambda h: h.type != "multi-beam")})
    h = _multi(design)[0]
    bumped = [x.model_copy(update={"required_range_deg": 90.0}) if x.joint == h.joint else x for x in zoomed.hinges]
    fig = preview.draw(zoomed.model_copy(update={"hinges": bumped}))
    az = fig.axes[1]
    assert f"hinge {h.joint}: multi-beam, 2 leaves" in az.get_title()
    assert sorted(t.get_text() for t in az.texts if t.get_text() in ("1", "2")) == ["1", "2"]


def test_a_leaf_has_no_nanometre_edges(design):
    """A leaf's arc is R ~10 mm: its two edges' fillet touch points fall 5-11 nm apart. Drawn as two
    vertices, that 5 nm edge snaps on the 1 nm grid to a jog pointing anywhere, which KLayout measured
    as an edge 9.76 µm from the pad face (the platform on RIE at 80×, a notch under the 10 µm trench).
    Every stretch of a drawn leaf is at least 100 nm long, and each fillet meets its beam at a vertex of
    the beam's own."""
    from memsyn_cli.hinges import geometry

    fillet = build.radii(10.0, 3.0, 0.05)[2]
    for h in _multi(design):
        parts = geometry.build(h, math.radians(h.required_range_deg), 0.05, fillet)
        for b in parts.drawn_beams:
            xy = np.asarray(b.exterior.coords)[:-1]
            assert np.hypot(*(np.roll(xy, -1, 0) - xy).T).min() >= geometry.SHORT_STRETCH_UM
        beam_xy = np.vstack([np.asarray(b.exterior.coords) for b in parts.drawn_beams])
        for r in parts.roots:
            for f in getattr(r.fillets, "geoms", [r.fillets]):
                # the fillet's vertex on the beam edge (the touch point T) is one of the beam's vertices
                fx = np.asarray(f.exterior.coords)
                d = np.min(np.hypot(*(fx[:, None, :] - beam_xy[None, :, :]).transpose(2, 0, 1)), axis=1)
                assert np.sum(d < 1e-9) >= 2  # C (the face's beam corner) and T
