"""Finite-position synthesis: the exact 5-pose Burmester solve, side by side with pylinkage's
grid search (optional bench extra: `pip install pylinkage`); the pivot search of the position tasks
(issue 18): candidates per example spec and the time to rank them."""

from __future__ import annotations

import math

import numpy as np
from run import Case

from memsyn_cli.kinematics.analysis import positions
from memsyn_cli.kinematics.burmester_finite import burmester_pairs, four_pose_curves
from memsyn_cli.kinematics.displacement import dyad_lengths


def _poses():
    """Five coupler poses of the crank-rocker a, b, c, d = 120, 300, 250, 330 µm (specs/guidance_5pose.yaml)."""
    a, b, c, d = 120.0, 300.0, 250.0, 330.0
    L, E, _ = positions(a, b, c, d, np.radians([50, 62, 75, 88, 100]), 1.0)
    ang = np.arctan2(E[:, 1] - L[:, 1], E[:, 0] - L[:, 0])
    P = L + np.stack([150 * np.cos(ang) - 90 * np.sin(ang), 150 * np.sin(ang) + 90 * np.cos(ang)], -1)
    return np.c_[P, ang]


POSES = _poses()
TRUE = [((0.0, 0.0), 120.0), ((330.0, 0.0), 250.0)]


def _err(centers, circles):
    out = []
    for m, k in zip(centers, circles):
        lj = dyad_lengths(POSES, m, k)
        out.append(float(np.ptp(lj) / lj[0]))
    return out


def _found_true(centers, lengths):
    return sum(any(math.dist(m, c0) < 1e-6 * 330 and abs(l - l0) < 1e-6 * l0 for m, l in zip(centers, lengths))
               for c0, l0 in TRUE)


def memsyn_run():
    return burmester_pairs(POSES)


def memsyn_note(pairs):
    errs = _err([p.center for p in pairs], [p.circle for p in pairs])
    true = _found_true([p.center for p in pairs], [p.length for p in pairs])
    return f"{len(pairs)} pairs, {true}/2 true dyads, max dyad length error {max(errs):.1e}"


def pylinkage_run():
    from pylinkage.synthesis._types import Pose
    from pylinkage.synthesis.burmester import compute_circle_point_curve

    return compute_circle_point_curve([Pose(float(x), float(y), float(t)) for x, y, t in POSES])


def pylinkage_note(curves):
    circ = [(z.real, z.imag) for z in curves.circle_curve]
    cent = [(z.real, z.imag) for z in curves.center_curve]
    if not circ:
        return "0 pairs"
    errs = _err(cent, circ)
    true = _found_true(cent, [math.dist(m, k) for m, k in zip(cent, circ)])
    return f"{len(circ)} pairs, {true}/2 true dyads, dyad length error {min(errs):.1e}..{max(errs):.1e}"


def _peer_available():
    try:
        import pylinkage  # noqa: F401
        return pylinkage_run
    except ImportError:
        return None


CASES = [
    Case(name="finite: burmester 5-pose (exact, all real pairs)", run=memsyn_run, target_s=0.010, repeat=50,
         note=memsyn_note, peer=_peer_available(), peer_name="pylinkage"),
    Case(name="finite: 4-pose centre/circle-point curves (360 lines)", run=lambda: four_pose_curves(POSES[:4]),
         repeat=20),
]
if _peer_available():
    CASES.append(Case(name="finite: burmester 5-pose pylinkage 1.3 grid search (peer)", run=pylinkage_run, repeat=3,
                      note=pylinkage_note))


def _spec(path: str, **syn):
    from memsyn_cli.spec.design import DesignSpec
    from memsyn_cli.spec.loader import load

    spec, _ = load(path, DesignSpec)
    return spec.synthesis.model_copy(update=syn) if syn else spec.synthesis


def _search(path: str, **syn):
    from memsyn_cli.kinematics import method_module

    s = _spec(path, **syn)
    return lambda: method_module(s.method).candidates(None, None, s)


def _search_note(cands) -> str:
    ok = sum(all(c.passed for c in k.checks) for k in cands)
    return f"{len(cands)} candidates ({ok} pass their linkage checks), each exact"


def pylinkage_three_run():
    """pylinkage's 3-pose motion generation (samples of its circle-point curve paired) through guidance_3pose."""
    from pylinkage.synthesis._types import Pose
    from pylinkage.synthesis.motion_generation import motion_generation_3_poses

    s = _spec("specs/guidance_3pose.yaml")
    return motion_generation_3_poses([Pose(p.x_um, p.y_um, math.radians(p.angle_deg)) for p in s.poses])


def _peer_three():
    try:
        from pylinkage.synthesis.motion_generation import motion_generation_3_poses  # noqa: F401
        return pylinkage_three_run
    except ImportError:
        return None


CASES += [
    Case(name="finite: 3-pose pivot search (guidance_3pose: lattice, exact dyads, ranked pairs)",
         run=_search("specs/guidance_3pose.yaml"), repeat=3, note=_search_note, peer=_peer_three(),
         peer_name="pylinkage motion_generation"),
    Case(name="finite: 4-pose search along the centre-point curve (guidance_4pose, pivots preferred)",
         run=_search("specs/guidance_4pose.yaml"), repeat=3, note=_search_note),
    Case(name="finite: 5-pose every Burmester pair as candidates (guidance_5pose)",
         run=_search("specs/guidance_5pose.yaml"), repeat=3, note=_search_note),
    Case(name="path-timed: 3-point pivot search (path_timed's points 1, 3, 4; no pivots)",
         run=_search("specs/path_timed.yaml", points=_spec("specs/path_timed.yaml").points[::2][:1]
                     + _spec("specs/path_timed.yaml").points[2:], crank_pivot_um=None, rocker_pivot_um=None),
         repeat=3, note=_search_note),
]
