"""Finite-position guidance by construction: poses made by known four-bars must give them back."""

import math

import numpy as np
import pytest

from memsyn_cli.errors import InputError
from memsyn_cli.kinematics.analysis import positions
from memsyn_cli.kinematics.burmester_finite import (
    burmester_pairs,
    four_pose_curves,
    snap_center,
    synthesize,
)
from memsyn_cli.kinematics.displacement import (
    displacement,
    dyad_lengths,
    dyad_rows,
    pole,
    poles,
    pose_matrix,
    row_residual,
)
from memsyn_cli.kinematics.dyads import center_from_circle, circle_from_center
from memsyn_cli.spec.methods.burmester_finite import BurmesterFiniteSpec

# (a, b, c, d, coupler-point offset in the L-E frame, body angle offset, crank angles deg, branch, pivot shift, frame rotation)
LINKAGES = [
    (30.0, 80.0, 70.0, 90.0, (20.0, 35.0), 0.3, [40, 55, 70, 90, 110], 1.0, (0.0, 0.0), 0.0),
    (120.0, 300.0, 250.0, 330.0, (150.0, 90.0), -0.2, [57, 66, 75, 84, 93], 1.0, (15.0, -40.0), 0.4),
    (50.0, 120.0, 90.0, 100.0, (-30.0, 60.0), 1.0, [10, 40, 80, 130, 200], -1.0, (-200.0, 75.0), -1.1),
    (200.0, 150.0, 180.0, 120.0, (60.0, -20.0), 0.0, [0, 30, 60, 90, 120], 1.0, (5.0, 5.0), 2.5),  # double-crank
]


def make(lk):
    a, b, c, d, off, dth, degs, sig, shift, rotg = lk
    L, E, h = positions(a, b, c, d, np.radians(degs), sig)
    assert np.all(h > 0)
    ang = np.arctan2(E[:, 1] - L[:, 1], E[:, 0] - L[:, 0])
    off = np.asarray(off)
    P = L + np.stack([off[0] * np.cos(ang) - off[1] * np.sin(ang), off[0] * np.sin(ang) + off[1] * np.cos(ang)], -1)
    Rg = np.array([[math.cos(rotg), -math.sin(rotg)], [math.sin(rotg), math.cos(rotg)]])
    tf = lambda p: np.asarray(p) @ Rg.T + shift  # noqa: E731
    poses = np.c_[tf(P), ang + dth + rotg]
    D, M = tf(np.zeros(2)), tf(np.array([d, 0.0]))
    return poses, (D, tf(L[0])), (M, tf(E[0])), max(a, b, c, d)


def test_displacement_matrix_and_pole():
    p1, p2 = (10.0, 5.0, 0.2), (40.0, -3.0, 1.1)
    Dm = displacement(p1, p2)
    assert np.allclose(Dm @ pose_matrix(*p1), pose_matrix(*p2))
    P = pole(p1, p2)
    # the pole is the one fixed point of the displacement (seed Eqs. 4-5)
    assert np.allclose(Dm @ np.r_[P, 1.0], np.r_[P, 1.0], atol=1e-12)
    assert pole(p1, (50.0, 7.0, 0.2)) is None


@pytest.mark.parametrize("lk", LINKAGES)
def test_five_poses_give_back_the_linkage(lk):
    poses, (D, L1), (M, E1), scale = make(lk)
    pairs = burmester_pairs(poses)
    assert len(pairs) in (2, 4)
    for centre, circ in ((D, L1), (M, E1)):
        dist = min(np.hypot(*(p.center - centre)) + np.hypot(*(p.circle - circ)) for p in pairs)
        assert dist <= 1e-9 * scale
    for p in pairs:  # no spurious pair: each keeps its length at every pose
        lj = dyad_lengths(poses, p.center, p.circle)
        assert np.ptp(lj) <= 1e-9 * lj[0]
        assert np.max(np.abs(row_residual(dyad_rows(poses), p.center, p.circle))) <= 1e-7 * scale ** 2


def test_five_poses_without_real_pairs_is_an_input_error():
    P = [[8.565, 23.681, -0.218], [80.127, 58.216, 0.033], [9.413, 43.313, -0.139], [47.905, 15.974, 0.174],
         [73.458, 11.367, 0.476]]
    assert burmester_pairs(np.array(P)) == []
    spec = BurmesterFiniteSpec(method="burmester-finite",
                               poses=[{"x_um": x, "y_um": y, "angle_deg": math.degrees(t)} for x, y, t in P])
    with pytest.raises(InputError) as exc:
        synthesize(None, None, spec)
    assert exc.value.field == "synthesis.poses"


def test_four_pose_centre_curve_through_the_six_poles_and_pole_quadrilateral():
    poses, (D, L1), (M, E1), scale = make(LINKAGES[1])
    poses = poses[:4]
    rows = dyad_rows(poses)
    pl = poles(poses)
    for key, P in pl.items():
        assert np.hypot(*(snap_center(rows, P) - P)) <= 1e-9 * scale, key
    # the linkage's own pivots are centre points
    assert np.hypot(*(snap_center(rows, D) - D)) <= 1e-9 * scale
    c = four_pose_curves(poses, 72)
    w = c["center"].reshape(-1, 2)
    u = c["circle"].reshape(-1, 2)
    ok = np.all(np.isfinite(w), 1) & np.all(np.isfinite(u), 1)
    assert ok.sum() > 40
    for wi, ui in zip(w[ok], u[ok]):
        lj = dyad_lengths(poses, wi, ui)
        assert np.ptp(lj) <= 1e-8 * lj[0]
        # Burmester: a centre point sees opposite sides P12P23 and P34P14 of the opposite-pole
        # quadrilateral under equal (oriented, mod 180°) angles
        def ang(A, B):
            p, q = A - wi, B - wi
            return math.atan2(p[0] * q[1] - p[1] * q[0], p @ q)
        s = math.remainder(ang(pl["12"], pl["23"]) + ang(pl["34"], pl["14"]), math.pi)
        assert abs(s) < 1e-7


def test_three_pose_closed_forms():
    poses, (D, L1), (M, E1), scale = make(LINKAGES[0])
    poses = poses[:3]
    rows = dyad_rows(poses)
    w = center_from_circle(rows, L1)
    assert np.hypot(*(w - D)) <= 1e-9 * scale
    u = circle_from_center(rows, M)
    assert np.hypot(*(u - E1)) <= 1e-9 * scale
    # the centre of an arbitrary circle point is the circumcentre of its three positions
    q = np.array([13.0, -7.0])
    pts = np.array([(displacement(poses[0], p) @ np.r_[q, 1.0])[:2] for p in poses])
    (x1, y1), (x2, y2), (x3, y3) = pts
    dd = 2 * (x1 * (y2 - y3) + x2 * (y3 - y1) + x3 * (y1 - y2))
    cc = np.array([((x1**2 + y1**2) * (y2 - y3) + (x2**2 + y2**2) * (y3 - y1) + (x3**2 + y3**2) * (y1 - y2)) / dd,
                   ((x1**2 + y1**2) * (x3 - x2) + (x2**2 + y2**2) * (x1 - x3) + (x3**2 + y3**2) * (x2 - x1)) / dd])
    assert np.allclose(center_from_circle(rows, q), cc, rtol=1e-10)


def _spec(poses, **kw):
    return BurmesterFiniteSpec(method="burmester-finite",
                               poses=[{"x_um": x, "y_um": y, "angle_deg": math.degrees(t)} for x, y, t in poses], **kw)


def test_synthesize_five_poses_ranks_and_builds_prb():
    poses, (D, L1), (M, E1), scale = make(LINKAGES[1])
    res = synthesize(None, None, _spec(poses))
    rep = res.report
    assert rep["burmester_pairs"] == len(rep["dyads"]) in (2, 4)
    assert len(rep["fourbars"]) == len(rep["dyads"]) * (len(rep["dyads"]) - 1) // 2
    passed = [f["passed"] for f in rep["fourbars"]]
    assert passed == sorted(passed, reverse=True)  # failing candidates ranked below passing ones
    for f in rep["fourbars"]:
        assert f["reason"]
    assert all(c.passed for c in res.checks)
    for conf in res.prb.configurations:  # PRB link lengths hold at every pose
        for a, b in (("D", "L"), ("L", "E"), ("E", "M")):
            length = math.dist(res.prb.configurations[0][a], res.prb.configurations[0][b])
            assert abs(math.dist(conf[a], conf[b]) - length) <= 1e-9 * length


def test_two_and_four_pose_free_choices():
    poses, (D, L1), (M, E1), scale = make(LINKAGES[1])
    res = synthesize(None, None, _spec(poses[:4], center_points_um=[tuple(D + [2.0, -1.0]), tuple(M + [-3.0, 2.0])]))
    assert len(res.report["dyads"]) == 2 and res.prb is not None
    assert max(res.report["center_points_snapped_um"]) < 10.0
    assert "curves" in res.report
    res2 = synthesize(None, None, _spec(poses[:2], circle_points_um=[tuple(L1), tuple(E1)],
                                        center_points_um=[tuple(D + [1.0, 1.0]), tuple(M)]))
    for dy in res2.report["dyads"]:
        assert dy["length_error_rel"] <= 1e-12
    with pytest.raises(InputError):  # both free choices for three poses over-determine the dyads
        synthesize(None, None, _spec(poses[:3], circle_points_um=[tuple(L1)], center_points_um=[tuple(D)]))
    searched = synthesize(None, None, _spec(poses[:3]))  # none: the pivot search's best (tests/test_position_search.py)
    assert searched.report["candidate"]["rank"] == 1 and searched.prb is not None
