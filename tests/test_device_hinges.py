"""Hinges that keep their centre (issue 10): translational stiffness at the centre of elastic weights,
and beams in parallel, against closed forms derived here by hand.

Uniform semicircle, isotropic, radius R, centred at the origin, apex on +x: r(φ) = R(cos φ, sin φ),
φ ∈ [-π/2, π/2], ds = R dφ, tangent t = (-sin φ, cos φ), normal n = (cos φ, sin φ). Its centre of
elastic weights is C = (2R/π, 0). At C a force F gives, by Castigliano (memsyn_cli.mechanics.linear),
    C_xx = ∫ (y - y_C)² ds/EI + ∫ t_x² ds/EA + χ ∫ n_x² ds/GA
         = R³/EI ∫ sin²φ dφ + R/EA ∫ sin²φ dφ + χR/GA ∫ cos²φ dφ = (π/2)(R³/EI + R/EA + χR/GA)
    C_yy = ∫ (x - x_C)² ds/EI + ...   with ∫ (R cos φ - 2R/π)² R dφ = R³ (π/2 - 8/π + 4/π) = R³ (π/2 - 4/π)
         = (π/2 - 4/π) R³/EI + (π/2)(R/EA + χR/GA)
    C_θθ = πR/EI,  all couplings zero.
The semicircle is soft along its axis of symmetry: 1/C_xx ≈ EI/(1.571 R³) (DESIGN.md §6).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from memsyn_cli.mechanics import beam as B
from memsyn_cli.mechanics import linear
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.material import MaterialSpec

R, W, D = 80.0, 3.0, 50.0
ISO = resolve(MaterialSpec(E_GPa=169.0, nu=0.22))


def _closed_form(R, w, d, mat):
    E, G, chi = mat.E_at(np.array([0.0]))[0], mat.G_at(np.array([0.0]))[0], 1.2
    EI, EA, GA = E * d * w**3 / 12, E * d * w, G * d * w
    axial_shear = math.pi / 2 * (R / EA + chi * R / GA)
    return math.pi / 2 * R**3 / EI + axial_shear, (math.pi / 2 - 4 / math.pi) * R**3 / EI + axial_shear, math.pi * R / EI


def test_semicircle_translational_compliance_closed_form():
    b = B.arc((0.0, 0.0), R, -90.0, 180.0, W, D, ISO)
    C = B.elastic_center(b)
    assert np.allclose(C, (2 * R / math.pi, 0.0), atol=1e-9 * R)
    cxx, cyy, ctt = _closed_form(R, W, D, ISO)
    CC = linear.compliance(b, C)
    assert CC[0, 0] == pytest.approx(cxx, rel=1e-10)
    assert CC[1, 1] == pytest.approx(cyy, rel=1e-10)
    assert CC[2, 2] == pytest.approx(ctt, rel=1e-10)
    assert np.max(np.abs([CC[0, 1], CC[0, 2], CC[1, 2]])) <= 1e-10 * cxx
    assert np.allclose(linear.translational_stiffness(b), [1 / cxx, 1 / cyy], rtol=1e-10)


def test_two_beams_in_parallel_keep_one_centre():
    """A semicircle and its copy turned 90° about their common centre of elastic weights J: the pair turns
    about J under a couple (its centre is on the joint), its rotational stiffnesses add, and it is equally
    stiff in every direction, 1/C_xx + 1/C_yy (the soft axis of one is the stiff axis of the other)."""
    J = np.array([2 * R / math.pi, 0.0])
    a = B.arc((0.0, 0.0), R, -90.0, 180.0, W, D, ISO)
    O2 = J + np.array([0.0, -2 * R / math.pi])  # turned +90° about J: the arc centre goes to J + rot90(O - J)
    b = B.arc(tuple(O2), R, 0.0, 180.0, W, D, ISO)
    assert np.allclose(B.elastic_center(b), J, atol=1e-9 * R)
    P = np.array([10.0, 30.0])  # any common reference point
    pair = linear.parallel([linear.compliance(a, P), linear.compliance(b, P)])
    assert np.allclose(linear.centre_of(pair, P), J, atol=1e-9 * R)
    cxx, cyy, ctt = _closed_form(R, W, D, ISO)
    at_J = linear.transfer(pair, P, J)
    k = np.linalg.inv(at_J[:2, :2])
    assert np.allclose(k, np.eye(2) * (1 / cxx + 1 / cyy), rtol=1e-9)
    assert 1 / at_J[2, 2] == pytest.approx(2 / ctt, rel=1e-10)


def test_longer_sweep_keeps_the_centre_better():
    """The loop's hinge variant: at the radius the profiles need, R_fit = (2 r_p + 2 g + w/2)/(1 - sin α/α),
    a 220° arc has a smaller ratio of rotational to soft translational stiffness than a semicircle
    (the joint force moves it less per unit of couple it carries)."""
    w, g = 3.0, 5.0
    rp = max(g, 2 * w)
    ratio = {}
    for sweep in (180.0, 220.0):
        a = math.radians(sweep) / 2
        r = (2 * rp + 2 * g + w / 2) / (1 - math.sin(a) / a)
        b = B.arc((0.0, 0.0), r, 90 - sweep / 2, sweep, w, D, ISO)
        ratio[sweep] = B.rotational_stiffness(b) / linear.translational_stiffness(b)[0]
    assert ratio[220.0] < 0.75 * ratio[180.0]


def test_drawn_hinges_report_their_translational_stiffness(tmp_path):
    """The placed hinge's figure is the drawn beam's: the same closed form for an isotropic semicircle."""
    from memsyn_cli.pipeline import run
    from memsyn_cli.spec.design import DesignSpec
    from tests.common import fourbar_spec

    import yaml

    raw = yaml.safe_load(fourbar_spec("iso"))
    raw.update(material={"E_GPa": 169.0, "nu": 0.22}, hinges={"sweep_deg": 180.0}, validation={"enabled": False})
    d = run(DesignSpec.model_validate(raw))
    for h in d.hinges:
        cxx, cyy, _ = _closed_form(h.beam.radius_um, h.beam.width_um, 50.0, ISO)
        assert h.translational_stiffness_uN_per_um == pytest.approx((1 / cxx, 1 / cyy), rel=1e-9)


def test_validated_strain_resizes_a_beam_by_the_rule_and_at_most_twice_a_round():
    """design_loop.learn: a beam over the strain limit is sized for (device strain / pure-couple strain)
    × 1.02, or the remaining excess over what was learnt, but never more than 2× the last size in one
    round (a spurious strain of 22.8 once asked for 4885×)."""
    from types import SimpleNamespace as NS

    from memsyn_cli.design_loop import _Learnt, learn

    mat = NS(strain_limit=0.005)

    def judged(strain):
        return NS(checks=[NS(name="validation-strain", passed=False)],
                  hinges=[NS(joint="D", peak_strain_at_required=0.004, gap_um=5.0)],
                  validation=NS(hinges=[NS(joint="D", peak_strain=strain, min_gap_um=1.0)]))

    first, _ = learn(_Learnt(), judged(0.006), mat)
    assert first.strain["D"] == pytest.approx(0.006 / 0.004 * 1.02)
    again, _ = learn(first, judged(0.0055), mat)
    assert again.strain["D"] == pytest.approx(max(0.0055 / 0.004, first.strain["D"] * 0.0055 / 0.005) * 1.02)
    wild, what = learn(_Learnt(), judged(22.8), mat)
    assert wild.strain["D"] == pytest.approx(2.0) and "2.00×" in what
