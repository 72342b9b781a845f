"""Freudenstein synthesis against the seed's Table 2 and by round trip from known linkages."""

import math

import numpy as np
import pytest

from memsyn_cli import kinematics
from memsyn_cli.errors import InputError
from memsyn_cli.spec.design import DesignSpec
from memsyn_cli.topology import graph


def synth(mechanism, pairs, **extra):
    spec = DesignSpec.model_validate({"name": "t", "mechanism": mechanism,
                                      "synthesis": {"method": "freudenstein", "precision_pairs_deg": pairs, **extra}})
    return kinematics.synthesize(graph.build(spec.mechanism), spec.mechanism, spec.synthesis)


def test_table2_platform():
    r = synth({"kind": "parallel-platform-3dof", "p_um": 30, "h_um": 50}, [[105, 37], [115, 59], [135, 81]])
    L = {k: v.length_um for k, v in r.prb.links.items()}
    # seed Table 2 rounds to whole micrometres
    assert round(L["a"]) == 27 and round(L["b"]) == 36 and round(L["c"]) == 22
    # the issue's unrounded values
    assert L["a"] == pytest.approx(26.75, abs=0.005)
    assert L["b"] == pytest.approx(36.06, abs=0.005)
    assert L["c"] == pytest.approx(22.03, abs=0.005)
    assert L["d"] == pytest.approx(math.hypot(30, 50), rel=1e-12)
    assert r.report["precision_error_deg_max"] < 1e-9


def test_platform_geometry_is_consistent():
    """Each PRB link keeps its length at every precision configuration; M never moves; the
    platform turns by the prescribed psi differences (seed §4.1: only rotations are asked)."""
    r = synth({"kind": "parallel-platform-3dof", "p_um": 30, "h_um": 50}, [[105, 37], [115, 59], [135, 81]])
    prb = r.prb
    for conf in prb.configurations:
        for name, link in prb.links.items():
            if len(link.joints) == 2 and not link.virtual:
                a, b = (np.asarray(conf[j]) for j in link.joints)
                assert np.linalg.norm(a - b) == pytest.approx(link.length_um, rel=1e-9), name
        assert conf["M"] == pytest.approx((0.0, 50.0))
    ang = [math.degrees(math.atan2(c["P_r"][1] - c["P"][1], c["P_r"][0] - c["P"][0])) for c in prb.configurations]
    # mirror convention: the platform turns by -(psi_i - psi_2)
    assert ang[0] - ang[1] == pytest.approx(-(37 - 59), abs=1e-9)
    assert ang[2] - ang[1] == pytest.approx(-(81 - 59), abs=1e-9)


def output_angle(d, a, b, c, phi, branch):
    """Independent closed form: A cos(psi) + B sin(psi) = C for the output angle."""
    A = 2 * c * (d - a * math.cos(phi))
    B = -2 * a * c * math.sin(phi)
    C = b * b - a * a - c * c - d * d + 2 * a * d * math.cos(phi)
    r = math.hypot(A, B)
    base = math.atan2(B, A)
    sols = [base + math.acos(C / r), base - math.acos(C / r)]
    for psi in sols:
        L = np.array([a * math.cos(phi), a * math.sin(phi)])
        E = np.array([d + c * math.cos(psi), c * math.sin(psi)])
        M = np.array([d, 0.0])
        cross = (M - L)[0] * (E - L)[1] - (M - L)[1] * (E - L)[0]
        if (cross > 0) == (branch == "open"):
            return psi
    raise AssertionError


@pytest.mark.parametrize("dims,phis,branch", [
    ((1000, 300, 900, 700), (40, 70, 100), "open"),
    ((1000, 300, 900, 700), (40, 70, 100), "crossed"),
    ((400, 120, 350, 300), (10, 55, 120), "open"),
    ((260, 45, 140, 200), (60, 70, 85), "crossed"),
])
def test_round_trip_known_fourbar(dims, phis, branch):
    d, a, b, c = dims
    pairs = [[f, math.degrees(output_angle(d, a, b, c, math.radians(f), branch))] for f in phis]
    r = synth({"kind": "fourbar", "ground_um": d}, pairs)
    L = r.prb.links
    assert L["input"].length_um == pytest.approx(a, rel=1e-9)
    assert L["coupler"].length_um == pytest.approx(b, rel=1e-9)
    assert L["output"].length_um == pytest.approx(c, rel=1e-9)
    assert r.report["branch"] == branch
    assert r.report["precision_error_deg_max"] < 1e-8


def test_issue_example_gives_300_900_700():
    r = synth({"kind": "fourbar", "ground_um": 1000}, [[40, 92.157557], [70, 97.957011], [100, 109.162497]])
    L = r.prb.links
    assert (L["input"].length_um, L["coupler"].length_um, L["output"].length_um) == pytest.approx((300, 900, 700), abs=1e-3)


@pytest.mark.parametrize("pairs,needle", [
    ([[40, 90], [40, 90], [100, 110]], "singular"),
    ([[10, 100], [50, 20], [90, -40]], "branch/circuit defect"),  # a negative length is flipped (issue 13), then defective
    ([[10, 170], [20, 160], [30, 150]], "singular"),  # phi + psi = 180° at every pair: dependent rows
])
def test_no_real_solution(pairs, needle):
    with pytest.raises(InputError) as e:
        synth({"kind": "fourbar", "ground_um": 1000}, pairs)
    assert needle in e.value.message and e.value.field == "synthesis.precision_pairs_deg"


def test_branch_switch_refused():
    """Pairs taken from both assemblies of one linkage fit Freudenstein's equation exactly, but
    no single branch passes through them: refused."""
    d, a, b, c = 1000, 300, 900, 700
    pairs = [[f, math.degrees(output_angle(d, a, b, c, math.radians(f), br))]
             for f, br in ((40, "open"), (70, "crossed"), (100, "open"))]
    with pytest.raises(InputError) as e:
        synth({"kind": "fourbar", "ground_um": d}, pairs)
    assert "branch" in e.value.message
