"""The mends for the examples that the etch corners and root factors broke: guidance_5pose (a device whose strain
passes nominally but fails at an etch corner is re-sized by the corner's strain), arc_generator (a root relief
never reaches into its pad) and guidance_3pose (the loop judges a design's modes before taking it)."""

import dataclasses
from types import SimpleNamespace as NS

import numpy as np
import pytest
import shapely

from memsyn_cli import design_rounds as dr
from memsyn_cli.checks import check
from memsyn_cli.hinges import geometry
from memsyn_cli.hinges.model import ArcBeam
from memsyn_cli.layout.build import radii


def _judged(nominal_peak: float, corner_peaks: list[float]):
    hv = NS(joint="L", peak_strain=nominal_peak, min_gap_um=1.0)
    v = NS(hinges=[hv], peak_strain_max=nominal_peak, corners=[NS(peak_strain_max=p) for p in corner_peaks])
    h = NS(joint="L", peak_strain_at_required=0.004, gap_um=5.2)
    return NS(checks=[check("validation-strain", False, "over at the low corner", "L")], hinges=[h], validation=v)


def test_corner_ratio_is_worst_corner_over_nominal():
    v = NS(peak_strain_max=0.00475, corners=[NS(peak_strain_max=0.0052), NS(peak_strain_max=0.00475),
                                             NS(peak_strain_max=0.0043)])
    assert abs(dr.corner_strain_ratio(v) - 0.0052 / 0.00475) < 1e-12
    assert dr.corner_strain_ratio(NS(peak_strain_max=0.004, corners=[])) == 1.0  # corners not judged


def test_corner_only_strain_failure_resizes_the_beam():
    # nominal 0.475 % under the 0.5 % limit, the low corner 0.52 %: the beam must grow by at least 0.52 / 0.5
    material = NS(strain_limit=0.005)
    learnt, what = dr.learn(dr._Learnt(), _judged(0.00475, [0.0052, 0.00475, 0.0043]), material)
    f = learnt.strain.get("L", 1.0)
    assert f >= 0.0052 / 0.004 and f >= 0.0052 / 0.005, (f, what)
    assert "beam L" in what


# -- the arc generator's root notch: a root relief never reaches into its pad ---------------------------------------


G, WP, TOL = 10.2, 20.4, 0.01  # the arc generator's drawn trench and pad (joint L: R 116.7 µm, 3.2 µm beam)


@pytest.fixture(scope="module")
def parts():
    b = ArcBeam(center_um=(0.0, 0.0), radius_um=116.7, start_deg=-85.5, sweep_deg=180.0, width_um=3.2)
    fillet = radii(G, 3.0, TOL)[2]
    bp = geometry.beam_parts(b, G, WP, TOL, fillet)
    return bp, geometry._keep_offs([bp], G, TOL, fillet), fillet


def test_reliefs_stay_out_of_the_pads(parts):
    # a relief concentric with the fillet crossed the pad face by f × trench: the pad, kept whole, stood in it as a
    # tooth, 10.09 µm across from the relief's far arc (drawn trench 10.2): the notch the mask's DRC found
    bp, variants, _ = parts
    pads = shapely.union_all(bp.pads)
    plain = variants[-1].intersection(pads).area
    for k in variants[:-1]:
        assert k.intersection(pads).area - plain < 1e-3 * G ** 2, k.intersection(pads).area - plain


def test_reliefs_touch_each_fillet_at_its_foot_and_cover_its_circle(parts):
    # still a relief: each contains its fillet's circle (the trench's end one wide arc) and touches the pad face at
    # the fillet's foot, where the fillet's arc meets the face (a smooth end, no step)
    bp, variants, fillet = parts
    for c, (foot, away) in zip(bp.centres, bp.reliefs):
        assert abs(float(np.hypot(*(np.asarray(c) - foot))) - fillet) < 1e-9
        assert abs(float(np.dot(np.asarray(c) - foot, away))) < 1e-9  # the foot is the circle's tangent point
        for f in geometry.RELIEFS:
            r = geometry.relief(c, foot, away, fillet + f * G, TOL)
            assert r.buffer(1e-6).contains(geometry.disc(c, fillet, TOL))
            assert r.distance(shapely.Point(foot)) < 1e-6


# -- guidance_3pose's modal ratio: the loop judges the modes of a design before taking it as the candidate's pass ---


def _modes(ratio: float):
    return NS(mechanism_mode_Hz=4757.0, parasitic_mode_Hz=4757.0 * ratio, parasitic_ratio=ratio,
              out_of_plane_ratio=None, out_of_plane_Hz=[])


@pytest.mark.parametrize("ratio, passes", [(2.98, False), (3.2, True)])
def test_final_rejects_a_design_whose_parasitic_mode_is_too_near(monkeypatch, ratio, passes):
    from memsyn_cli.validation import modal

    c = dr._Candidates.__new__(dr._Candidates)
    c.prb, c.material = NS(scaled=lambda s: None), None
    c.spec = NS(validation=NS(modal=True, min_mode_ratio=3.0, judge_out_of_plane_modes=False))
    drawn = dr._Judged(1.0, (), 220.0, [], [check("hinge-fit", True, "fits")], "drawn", drawn=NS(bodies={}))
    monkeypatch.setattr(c, "draw", lambda j, tol: drawn, raising=False)
    monkeypatch.setattr(c, "masked", lambda j: j, raising=False)  # the mask's judgement: tests/test_loop_mask.py
    monkeypatch.setattr(modal, "of_device", lambda *a: _modes(ratio))
    validated = dataclasses.replace(drawn, validation=NS(), validation_checks=[check("validation-strain", True, "ok")])
    out = c.final(validated, 0.01)
    assert out.passed is passes, out.failed()
    assert passes or out.failed() == ["modal-ratio"]
