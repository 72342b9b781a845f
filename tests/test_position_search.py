"""Issue 18: the pivot search of rigid-body guidance and the position budgets, against independent values
(closed forms: dyads of a four-bar built here, the displacement-matrix constraint, the drawn device's
coupler positions re-evaluated against the spec's poses)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from memsyn_cli.kinematics import burmester_finite as bf
from memsyn_cli.kinematics import pivot_search as ps
from memsyn_cli.kinematics.displacement import dyad_lengths, dyad_rows, row_residual
from memsyn_cli.kinematics.fourbar import circle_intersections
from memsyn_cli.spec.methods.burmester_finite import BurmesterFiniteSpec

D0, M0 = (0.0, 0.0), (100.0, 0.0)  # the generating four-bar's pivots: round coordinates (on the search lattice)


def fourbar_poses(D, M, a, b, c, phis_deg, Puv):
    """Poses of a coupler frame (origin P, angle of L->E) of the four-bar D-L-E-M at the input angles."""
    D, M = np.array(D, float), np.array(M, float)
    out, dyads = [], None
    for k, ph in enumerate(np.radians(phis_deg)):
        L = D + a * np.array([math.cos(ph), math.sin(ph)])
        E = circle_intersections(L, b, M, c)[0]
        ex = (E - L) / b
        P = L + Puv[0] * ex + Puv[1] * np.array([-ex[1], ex[0]])
        out.append({"x_um": float(P[0]), "y_um": float(P[1]), "angle_deg": math.degrees(math.atan2(ex[1], ex[0]))})
        if k == 0:
            dyads = ((D, L), (M, E))
    return out, dyads


POSES, TRUTH = fourbar_poses(D0, M0, 80.0, 100.0, 90.0, (80.0, 95.0, 110.0), (50.0, 30.0))


def spec(poses=POSES, **kw):
    return BurmesterFiniteSpec(method="burmester-finite", poses=poses, **kw)


@pytest.fixture(scope="module")
def three():
    return bf.candidates(None, None, spec())


def test_every_candidate_is_exact_and_ranked(three):
    poses = bf.pose_array(spec())
    assert len(three) > 20
    for c in three:
        for dy in c.report["dyads"]:  # the dyad keeps its length through the poses: independent re-evaluation
            lj = dyad_lengths(poses, dy["center_um"], dy["circle_um"])
            assert np.ptp(lj) <= 1e-9 * lj[0]
    keys = [(not all(x.passed for x in c.checks), c.report["candidate"]["measures"]["score"]) for c in three]
    assert [c.report["candidate"]["rank"] for c in three] == list(range(1, len(three) + 1))
    assert keys[0][0] is False  # the first passes its linkage checks
    s = three[0].report["search"]
    c, r = np.asarray(s["region_center_um"]), s["region_radius_um"]
    ext = max(math.dist((p["x_um"], p["y_um"]), (q["x_um"], q["y_um"])) for p in POSES for q in POSES)
    assert r == pytest.approx(2 * ext)  # the stated default region: 2 × the poses' extent about their centroid
    for cand in three:
        for w in cand.report["candidate"]["freedoms"]["center_points_um"]:
            assert math.dist(w, c) <= r * (1 + 1e-12)


def test_the_generating_fourbars_dyads_are_sampled_exactly(monkeypatch):
    """By construction: its pivots are on the round-coordinate lattice, so the exact circle points are its own
    (to 1e-9 relative). Every sampled dyad kept here (the ranking keeps DYADS_KEPT of them)."""
    monkeypatch.setattr(ps, "DYADS_KEPT", 10 ** 6)
    monkeypatch.setattr(ps, "KEEP_SPACING", 0.0)
    s = spec(pivot_region={"center_um": (50.0, 60.0), "radius_um": 150.0})  # lattice step 10 µm
    dyads, extra = bf._lattice_dyads(bf.pose_array(s), s)
    assert extra["search"]["lattice_step_um"] == 10.0
    monkeypatch.setattr(ps, "DYADS_KEPT", 16)
    for w, u in TRUTH:
        hit = [d for d in dyads if np.allclose(d.center, w, rtol=0, atol=1e-12)]
        assert hit, f"pivot {w} not sampled"
        assert np.hypot(*(hit[0].circle - u)) <= 1e-9 * np.hypot(*u)
    pair = [next(d for d in dyads if np.allclose(d.center, w, atol=1e-12)) for w, _ in TRUTH]
    got = bf.ranked_pairs(bf.pose_array(s), pair, bf.pose_array(s)[:, :2], s, 150.0)
    L = got[0][0]["analysis"].lengths
    assert (L["ground"], L["input"], L["coupler"], L["output"]) == pytest.approx((100, 80, 100, 90), rel=1e-9) or \
        (L["ground"], L["input"], L["coupler"], L["output"]) == pytest.approx((100, 90, 100, 80), rel=1e-9)


@pytest.mark.parametrize("given", [1, 0])  # 1: the moving pivots given (centres on their bisectors); 0: the fixed
def test_two_poses_one_free_parameter_per_dyad(given):  # pivots given (circle points along their lines)
    key = ("center_points_um", "circle_points_um")[given]
    s = spec(POSES[:2], **{key: [tuple(TRUTH[0][given]), tuple(TRUTH[1][given])]},
             pivot_region={"center_um": (50.0, 0.0), "radius_um": 150.0})
    cands = bf.candidates(None, None, s)
    rows = dyad_rows(bf.pose_array(s))
    assert cands
    for c in cands[:20]:  # each dyad on its one row of (D2), the given end kept
        for dy in c.report["dyads"]:
            assert abs(row_residual(rows, dy["center_um"], dy["circle_um"])[0]) <= 1e-9 * dy["length_um"] ** 2
            end = dy["circle_um"] if given else dy["center_um"]
            assert any(np.allclose(end, t[given]) for t in TRUTH)


def test_four_poses_the_preference_ranks_first_and_its_move_is_reported():
    poses, _ = fourbar_poses(D0, M0, 80.0, 100.0, 90.0, (80.0, 90.0, 100.0, 110.0), (50.0, 30.0))
    s = spec(poses, center_points_um=[(3.0, -2.0), (97.0, 4.0)])
    cands = bf.candidates(None, None, s)
    first = cands[0]
    prefs = [(3.0, -2.0), (97.0, 4.0)]
    moved = first.report["center_points_snapped_um"]
    for w, g, m, truth in zip(first.report["candidate"]["freedoms"]["center_points_um"], prefs, moved, (D0, M0)):
        assert math.dist(w, g) == pytest.approx(m, rel=1e-9)  # the reported move is the move made
        assert m <= math.dist(g, truth) * (1 + 1e-9)  # onto the curve no farther than its known point
    detail = next(c for c in first.checks if c.name == "pivots-moved").detail
    assert all(f"{m:.3g} µm" in detail for m in moved)
    rows = dyad_rows(bf.pose_array(s))
    for c in cands:  # every candidate's dyads satisfy all three rows (D2): on the centre-point curve
        for dy in c.report["dyads"]:
            assert np.max(np.abs(row_residual(rows, dy["center_um"], dy["circle_um"]))) <= 1e-7 * dy["length_um"] ** 2
    assert len(cands) > 2


def test_five_poses_every_burmester_pair():
    poses, _ = fourbar_poses(D0, M0, 80.0, 100.0, 90.0, (80.0, 88.0, 96.0, 104.0, 112.0), (50.0, 30.0))
    s = spec(poses)
    pairs = bf.burmester_pairs(bf.pose_array(s))
    cands = bf.candidates(None, None, s)
    k = len(pairs)
    assert len(cands) == k * (k - 1)  # every pair, each way round
    assert any(np.allclose(sorted(map(tuple, c.report["candidate"]["freedoms"]["center_points_um"])),
                           sorted([D0, M0]), atol=1e-6) for c in cands)


def test_timed_path_three_points_pivots_searched():
    from memsyn_cli.kinematics import path_timed as pt
    from memsyn_cli.spec.methods.path_timed import PathTimedSpec

    pts = [(433.2938, 236.5666, 0.0), (341.9684, 248.2664, 24.0), (292.0364, 244.209, 36.0)]
    s = PathTimedSpec(method="path-timed", points=[{"x_um": x, "y_um": y, "crank_deg": b} for x, y, b in pts],
                      pivot_region={"radius_um": 700.0})
    cands = pt.candidates(None, None, s)
    assert len(cands) > 10 and pt.synthesize(None, None, s).report["candidate"]["rank"] == 1
    for c in cands:  # independent: the linkage's own configurations through the points at their crank rotations
        confs = c.prb.configurations
        a0 = math.atan2(confs[0]["L"][1] - confs[0]["D"][1], confs[0]["L"][0] - confs[0]["D"][0])
        for conf, (x, y, b) in zip(confs, pts):
            assert math.dist(conf["P"], (x, y)) <= 1e-9 * 500
            a = math.atan2(conf["L"][1] - conf["D"][1], conf["L"][0] - conf["D"][0])
            assert math.remainder(a - a0 - math.radians(b), 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
            for p, q in (("D", "L"), ("L", "E"), ("E", "M"), ("L", "P"), ("E", "P")):
                assert math.dist(conf[p], conf[q]) == pytest.approx(math.dist(confs[0][p], confs[0][q]), rel=1e-9)


def test_the_ball_point_a_straight_line_generator():
    from memsyn_cli.kinematics import burmester_infinitesimal as bi
    from memsyn_cli.kinematics.fourbar import Fourbar
    from memsyn_cli.spec.methods.burmester_infinitesimal import BurmesterInfinitesimalSpec

    base = dict(method="burmester-infinitesimal", fourbar_um={"crank": 45.0, "coupler": 140.0, "rocker": 200.0,
                                                              "frame": 260.0}, crank_angle_deg=70.0)
    s = BurmesterInfinitesimalSpec(**base, select={"ball": True})
    k = bi.synthesize(None, type("M", (), {"ground_um": None})(), s)
    sel = k.report["selected_point"]
    ic = k.report["inflection_circle"]
    B = complex(*sel["xy_um"])
    assert abs(abs(B - complex(*ic["center_um"])) - ic["diameter_um"] / 2) <= 1e-9 * ic["diameter_um"]
    assert sel["center_um"] is None and sel["index"] == "ball"
    # convergence: the deviation from the tangent line falls as t^4 (third-order contact), from the exact path
    fb = Fourbar(ground=260.0, input=45.0, coupler=140.0, output=200.0)
    t_hat = np.exp(1j * math.radians(sel["line_direction_deg"]))
    uv = complex(*sel["coupler_uv_um"])
    dev = [abs(((bi.coupler_path(fb, np.radians([70.0 + h]), "open", uv)[0] - B) * np.conj(t_hat)).imag)
           for h in (0.5, 1.0)]
    assert math.log2(dev[1] / dev[0]) > 3.8
    cands = bi.candidates(None, type("M", (), {"ground_um": None})(), BurmesterInfinitesimalSpec(**base))
    arms = [c.report["candidate"]["measures"]["arm_um"] for c in cands]
    assert arms == sorted(arms) and len(cands) == len(k.report["burmester_points"]) + len(k.report["ball_points"])
    assert any(c.report["candidate"]["freedoms"]["point"] == "ball" for c in cands)
