"""The drawn device's modes (memsyn_cli.validation.modal) against independent values: Euler–Bernoulli's
cantilever, a rigid body on one curved-beam hinge (√(k/I) with k = EI/L, exact for a uniform arc at its
elastic centre), and a four-bar's mechanism mode against the PRB linkage's own Rayleigh figure."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Point, box

from memsyn_cli import api
from memsyn_cli.mechanics import beam as beammod
from memsyn_cli.mechanics import corotational as cr
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.material import MaterialSpec
from memsyn_cli.validation import analysis as an
from memsyn_cli.validation import frame as fr
from memsyn_cli.validation import modal
from tests.conftest import ROOT

RHO = modal.SILICON_DENSITY_KG_M3 * 1e-18  # kg/µm³
MAT = resolve(MaterialSpec(E_GPa=169.0, nu=0.28, strain_limit=0.005))


def _cantilever(n: int, L=500.0, w=5.0, t=50.0, E=169e3):
    m = cr.straight_mesh(L, n, E * t * w**3 / 12, E * t * w, width=w)
    m = cr.Mesh(m.X, m.EI, m.EA, m.GA, m.width, t)
    return fr.Device(fr.Bodies(np.array([[L, 0.0]])), [fr.BeamLink("j", m, fr.GROUND, 0)], [])


def test_cantilever_against_euler_bernoulli():
    """f1 = 1.8751²/2π·√(EI/ρAL⁴) within 0.1 % at 16 elements (measured 1.3e-7), f2/f1 = (4.6941/1.8751)²,
    converging at fourth order (consistent mass)."""
    L, w, t, E = 500.0, 5.0, 50.0, 169e3
    f1 = 1.8751040687**2 / (2 * math.pi) * math.sqrt(E * t * w**3 / 12 / (RHO * t * w * L**4))
    err = {}
    for n in (8, 16):
        f = modal.modes(_cantilever(n), {}).frequencies_Hz
        err[n] = abs(f[0] / f1 - 1)
        assert f[1] / f[0] == pytest.approx((4.6940911330 / 1.8751040687) ** 2, rel=1e-3)
    assert err[16] < 1e-3
    assert err[8] / err[16] > 10  # fourth order: 2^4 = 16


def test_polygon_inertia_against_closed_forms():
    """A rectangle with a square hole: m = ρ t A, I_c = ρ t (bh(b²+h²)/12 − hole's)."""
    outer, hole = box(0, 0, 40, 10), box(5, 2, 9, 6)
    r = modal.polygon_inertia(outer.difference(hole), 50.0)
    A = 400 - 16
    assert r.mass == pytest.approx(RHO * 50 * A, rel=1e-12)
    cx = (400 * 20 - 16 * 7) / A
    cy = (400 * 5 - 16 * 4) / A
    assert r.centroid == pytest.approx([cx, cy], rel=1e-12)
    J = 400 * (40**2 + 10**2) / 12 + 400 * ((20 - cx) ** 2 + (5 - cy) ** 2) \
        - (16 * (4**2 + 4**2) / 12 + 16 * ((7 - cx) ** 2 + (4 - cy) ** 2))
    assert r.inertia == pytest.approx(RHO * 50 * J, rel=1e-12)


def test_a_rigid_body_on_one_curved_beam_hinge():
    """Its centroid on the arc's centre of elastic weights (2R/π from the arc centre, DESIGN.md §3), where
    rotation and translation decouple: the rotation mode is √(k/I_C)/2π with k = EI/L (a pure couple on
    a uniform arc). Within 0.2 % at 16 elements (the beam's own mass adds 3e-4)."""
    R, w, t = 100.0, 3.0, 50.0
    C = np.array([0.0, 2 * R / math.pi])
    b = beammod.arc((0.0, 0.0), R, 0.0, 180.0, w, t, MAT)
    dev = fr.Device(fr.Bodies(np.array([C])), [fr.BeamLink("j", cr.mesh(b, 16), fr.GROUND, 0)], [])
    rig = modal.polygon_inertia(Point(*C).buffer(300.0, 256), t)
    md = modal.modes(dev, {0: rig}, count=3)
    k = MAT.E_MPa * t * w**3 / 12 / (math.pi * R)
    rot = int(np.argmax(np.abs(md.shapes[2]) / np.linalg.norm(md.shapes[:3], axis=0)))
    assert md.frequencies_Hz[rot] == pytest.approx(math.sqrt(k / rig.inertia) / (2 * math.pi), rel=2e-3)


def _fourbar(scale: float, link_width_um=None, **hinges):
    spec = api.load_spec("specs/fourbar_function.yaml")
    spec = spec.model_copy(update={
        "validation": spec.validation.model_copy(update={"enabled": False}),
        "layout": spec.layout.model_copy(update={"scale": scale, "link_width_um": link_width_um}),
        "hinges": spec.hinges.model_copy(update=hinges)})
    d = api.synthesize(spec)
    assert d.layout is not None, [c.detail for c in d.checks if not c.passed]
    prb = d.prb.scaled(d.scale)
    r = an.roles(prb, "freudenstein")
    m = an.build(prb, d.hinges, resolve(spec.material), spec.process.depth_um, spec.validation, r)
    return modal.device_modes(m, modal.link_polygons(d.layout), spec.process.depth_um, inputs=r.inputs)


@pytest.fixture(scope="module")
def fourbar4():
    return _fourbar(4.0)


def test_fourbar_mechanism_mode_against_the_prb_rayleigh_figure(fourbar4):
    """√(K_eff/I_eff)/2π from the PRB linkage's velocity ratios, its hinges' stiffnesses and the links'
    polygon inertias: within 2 % at 4× (measured 1.2 %; an upper bound, since the device's hinges also
    translate and its beams have mass: at 1× the two take 3.7 % and 3.6 %)."""
    dm = fourbar4
    assert dm.kinds[0] == "mechanism" and dm.mechanism_share[0] > 0.99
    assert dm.mechanism_mode_Hz <= dm.rayleigh_Hz  # Rayleigh's quotient bounds the lowest mode from above
    assert dm.mechanism_mode_Hz == pytest.approx(dm.rayleigh_Hz, rel=0.02)
    assert dm.parasitic_ratio > 3


def test_hinge_width_raises_the_mechanism_mode():
    """Beams 3.2 → 4 µm at a fixed radius and link width (3.2 µm: the least the process allows, its minimum line at
    the high etch corner): k ∝ w³, so f ∝ w^1.5 when the links carry the inertia (5 %; the pads, which follow the
    beam width, add a little). Arcs of R 120 µm: at R 100 the 3.2 µm device's mask leaves a 3.93 µm notch beside
    joint D (the drc-notch limit 4.4 µm), which the design loop refuses since it judges each candidate's mask."""
    f3 = _fourbar(4.0, link_width_um=20.0, radius_um=120.0, width_um=3.2).mechanism_mode_Hz
    f4 = _fourbar(4.0, link_width_um=20.0, radius_um=120.0, width_um=4.0).mechanism_mode_Hz
    assert f4 / f3 == pytest.approx((4 / 3.2) ** 1.5, rel=0.05)


def test_a_device_free_at_rest_fails_the_mode_check_instead_of_dividing_by_zero():
    """A mechanism mode of 0 Hz (a body nothing holds at rest, as function_search's best device from x = 0 had at its
    dead point) is a failed modal-ratio naming it, never a ZeroDivisionError."""
    from memsyn_cli.validation.modal import DeviceModes, mode_check

    fields = DeviceModes.model_fields
    base = {k: (f.default if f.default is not None else None) for k, f in fields.items() if not f.is_required()}
    need = {k: None for k, f in fields.items() if f.is_required()}
    dm = DeviceModes.model_construct(**{**base, **need, "frequencies_Hz": [0.0, 100.0], "kinds": ["mechanism", "parasitic"],
                                        "mechanism_mode_Hz": 0.0, "parasitic_mode_Hz": 100.0, "parasitic_ratio": None,
                                        "out_of_plane_Hz": [], "out_of_plane_ratio": None})
    c = mode_check(dm, 3.0)
    assert not c.passed and "no stiffness" in c.detail


@pytest.fixture(scope="module")
def log10_leaves():
    """function_log10's sixth-ranked linkage (the first its screen keeps) drawn at 5× with multi-beam leaves at
    E, L, M and 180° arcs at D: the device the design search validated and then refused on its modes."""
    from memsyn_cli import kinematics
    from memsyn_cli.design_rounds import _Candidates, _Learnt
    from memsyn_cli.spec.design import DesignSpec
    from memsyn_cli.spec.loader import load
    from memsyn_cli.topology import graph

    spec, _ = load(ROOT / "specs" / "function_log10.yaml", DesignSpec)
    kins = kinematics.candidates(graph.build(spec.mechanism), spec.mechanism, spec.synthesis,
                                 range_margin=spec.validation.range_margin or spec.hinges.range_margin)
    (kin,) = [k for k in kins if k.report["candidate"]["rank"] == 6]
    cands = _Candidates(kin.prb, spec, resolve(spec.material))
    variant = (("joint_types", (("E", "multi-beam"), ("L", "multi-beam"), ("M", "multi-beam"))),
               ("sweep_deg", 180.0), ("type", "arc"))
    j = cands.drawn(5.0, variant, _Learnt())
    assert j.reached == "drawn" and j.passed, j.failed()
    return modal.of_device(kin.prb.scaled(5.0), j.hinges, j.drawn.bodies, spec, resolve(spec.material))


def test_a_one_dof_device_has_one_mechanism_mode_below_its_rayleigh_figure(log10_leaves):
    """A one-degree-of-freedom device has one mechanism mode, and Rayleigh's quotient of the PRB motion bounds it
    from above. On this device a stiff mode of the leaves (148 kHz) also moves the bodies largely along the PRB
    motion (share 0.73): taken for a second mechanism mode, it set the ratio (0.07, the design refused) though the
    lowest mode (share > 0.99) lies 7 % under the Rayleigh figure and the first mode that is not the mechanism is
    7× above it."""
    dm = log10_leaves
    assert dm.kinds.count("mechanism") == 1 and dm.kinds[0] == "mechanism" and dm.mechanism_share[0] > 0.99
    assert dm.mechanism_mode_Hz == dm.frequencies_Hz[0] <= dm.rayleigh_Hz
    assert dm.mechanism_mode_Hz == pytest.approx(dm.rayleigh_Hz, rel=0.15)
    assert max(dm.mechanism_share[1:]) > modal.MECHANISM_SHARE  # the case: a stiffer mode with a large share
    assert dm.parasitic_mode_Hz == dm.frequencies_Hz[1] and dm.parasitic_ratio > 3


def test_classify_takes_one_mechanism_mode_per_degree_of_freedom():
    assert modal.classify([0.999, 1e-4, 0.73], 1) == ["mechanism", "parasitic", "parasitic"]
    assert modal.classify([0.98, 0.97, 0.1, 0.99], 3) == ["mechanism", "mechanism", "parasitic", "mechanism"]
    assert modal.classify([0.3, 0.2], 1) == ["parasitic", "parasitic"]  # the PRB motion is no mode of this device
