"""Rigid-body guidance through 2-5 finite poses (Burmester), exactly, on displacement matrices.

Each R-R dyad (centre w, circle point u at pose 1) satisfies one row of (D2) per displacement
D_1j (memsyn_cli.kinematics.displacement):

    k_p p + k_q q + b·w + c·u + e = 0,   p = w·u,  q = wᵀ J u.

2 poses   one row: give the circle point and a fixed-pivot location; the centre is that
          location snapped onto the perpendicular bisector (closed form).
3 poses   two rows: give the circle points (centre = circumcentre) or the centre points
          (circle point by a 2x2 linear solve).
4 poses   three rows: for a fixed w they are linear in (u, 1), so the centre-point curve is
          det M(w) = 0 (a circular cubic through the six poles); the circle-point curve is its
          image u(w). On a line w = w₀ + t t̂ through a known curve point the cubic in t has
          the root 0, so the rest of the line's points come from a quadratic: the curves are
          traced exactly, line by line. A given approximate centre is snapped onto the cubic
          along its gradient (a cubic in t, closed form).
5 poses   four rows: treat p, q as unknowns too. The rows are then linear in (p, q, w, u):
          solving for p, q and two coordinates leaves two free coordinates f, and p = w·u,
          q = wᵀJu become two conics in f. Their common points (at most 4: the Burmester
          point pairs; the two spurious circular points of the bilinear system are gone by
          construction) come from the hidden-variable resultant: the 4x4 Sylvester matrix
          S(x) = S₀ + x S₁ + x² S₂ of the two quadratics in y, linearised to an 8x8
          generalised eigenproblem; each eigenvector is (y³, y², y, 1)-proportional and gives
          y. One Newton step on the conics polishes each root. No search, no spurious pairs.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from memsyn_cli.checks import check
from memsyn_cli.errors import InputError
from memsyn_cli.kinematics import KinematicsResult, fourbar
from memsyn_cli.kinematics import analysis as an
from memsyn_cli.kinematics.displacement import J, apply, displacements, dyad_rows, poles, row_residual
from memsyn_cli.kinematics.dyads import (
    Dyad,
    center_from_circle,
    circle_from_center,
    fourbar_configurations,
    project_on_line,
    u_system,
    w_system,
)

MECHANISMS = ("fourbar",)
FIGURES = {"guidance.png": "memsyn_cli.export.finite_plot:guidance_figure"}
FIELD = "synthesis.poses"


# --------------------------------------------------------------------------- 5 rows of (D2) minus one

def _det3_poly(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Coefficients c0..c3 of det(A + t B) for stacks of 3x3 matrices (multilinearity in columns)."""
    def det(a, b, c):
        return np.einsum("...i,...i->...", a, np.cross(b, c))
    a = [A[..., :, k] for k in range(3)]
    b = [B[..., :, k] for k in range(3)]
    c0 = det(a[0], a[1], a[2])
    c1 = det(b[0], a[1], a[2]) + det(a[0], b[1], a[2]) + det(a[0], a[1], b[2])
    c2 = det(a[0], b[1], b[2]) + det(b[0], a[1], b[2]) + det(b[0], b[1], a[2])
    c3 = det(b[0], b[1], b[2])
    return np.stack([c0, c1, c2, c3], -1)


def _M_affine(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M(w) = M0 + w_x Mx + w_y My with M(w) (u, 1) = 0 the u-form of three rows."""
    def M(w):
        A, rhs = u_system(rows, w)
        return np.c_[A, -rhs]
    M0 = M(np.zeros(2))
    return M0, M(np.array([1.0, 0.0])) - M0, M(np.array([0.0, 1.0])) - M0


def snap_center(rows: np.ndarray, w_guess) -> np.ndarray:
    """A point of the centre-point cubic near w_guess: the cubic along the gradient line, nearest root."""
    M0, Mx, My = _M_affine(rows)
    w0 = np.asarray(w_guess, float)
    M = M0 + w0[0] * Mx + w0[1] * My
    cof = np.stack([np.cross(M[1], M[2]), np.cross(M[2], M[0]), np.cross(M[0], M[1])])  # d det = Σ cof ∘ dM
    g = np.array([np.sum(cof * Mx), np.sum(cof * My)])
    ng = np.hypot(*g)
    t_hat = g / ng if ng > 0 else np.array([1.0, 0.0])
    coef = _det3_poly(M, t_hat[0] * Mx + t_hat[1] * My)
    roots = np.roots(coef[::-1])
    real = roots[np.abs(roots.imag) <= 1e-7 * (1 + np.abs(roots.real))].real
    if len(real) == 0:
        raise ValueError("no real point of the centre-point curve near the given point")
    t = real[np.argmin(np.abs(real))]
    return w0 + t * t_hat


def trace_center_curve(rows: np.ndarray, through, n_lines: int = 360) -> tuple[np.ndarray, np.ndarray]:
    """Points of the centre-point cubic on n_lines lines through the curve point `through`.

    Returns (angles, points) with points (n_lines, 2, 2): the two further intersections of each
    line (NaN where complex).
    """
    M0, Mx, My = _M_affine(rows)
    p0 = np.asarray(through, float)
    th = np.linspace(0.0, np.pi, n_lines, endpoint=False)
    dirs = np.stack([np.cos(th), np.sin(th)], -1)
    A = M0 + p0[0] * Mx + p0[1] * My
    B = dirs[:, 0, None, None] * Mx + dirs[:, 1, None, None] * My
    c = _det3_poly(np.broadcast_to(A, B.shape), B)  # c0 ≈ 0 on the curve
    qa, qb, qc = c[:, 3], c[:, 2], c[:, 1]
    disc = qb * qb - 4 * qa * qc
    sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
    with np.errstate(divide="ignore", invalid="ignore"):
        # numerically stable pair of roots
        qq = -0.5 * (qb + np.copysign(sq, qb))
        t1 = np.where(np.abs(qa) > 0, qq / qa, np.nan)
        t2 = np.where(np.abs(qq) > 0, qc / qq, np.nan)
    pts = p0 + np.stack([t1, t2], -1)[..., None] * dirs[:, None, :]
    return th, pts


def circle_of_center(rows: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Circle points u(w) for centre points on the curve (rank-2 M(w)): null vector by cross products."""
    w = np.atleast_2d(w)
    M0, Mx, My = _M_affine(rows)
    M = M0 + w[:, 0, None, None] * Mx + w[:, 1, None, None] * My
    cands = np.stack([np.cross(M[:, 0], M[:, 1]), np.cross(M[:, 1], M[:, 2]), np.cross(M[:, 0], M[:, 2])], 1)
    k = np.argmax(np.linalg.norm(cands, axis=-1), axis=1)
    v = cands[np.arange(len(w)), k]
    with np.errstate(divide="ignore", invalid="ignore"):
        return v[:, :2] / v[:, 2:3]


# --------------------------------------------------------------------------- 4 rows: two conics

def _conics(rows: np.ndarray):
    """Reduce four rows of (D2) to two conics in two free coordinates. Returns (C1, C2, Z, cond)."""
    A = rows[:, :6]
    rhs = -rows[:, 6]
    best = None
    for free in itertools.combinations(range(4), 2):
        dep = [0, 1] + [2 + k for k in range(4) if k not in free]
        Ad = A[:, dep]
        cond = np.linalg.cond(Ad)
        if best is None or cond < best[0]:
            best = (cond, free, dep)
    cond, free, dep = best
    if not np.isfinite(cond) or cond > 1e13:
        raise ValueError("degenerate poses: the dyad equations are dependent")
    Ad_inv = np.linalg.inv(A[:, dep])
    X0 = Ad_inv @ rhs
    X1 = -Ad_inv @ A[:, [2 + k for k in free]]
    X = np.c_[X1, X0]  # (4, 3): dep unknowns as affine maps of f̂ = (f1, f2, 1)
    Z = np.zeros((4, 3))  # z = (wx, wy, ux, uy) in f̂
    for i, k in enumerate(free):
        Z[k, i] = 1.0
    for row, idx in zip(X[2:], dep[2:]):
        Z[idx - 2] = row
    P, Q = X[0], X[1]
    W, U = Z[:2], Z[2:]
    e3 = np.array([0.0, 0.0, 1.0])
    sym = lambda m: 0.5 * (m + m.T)  # noqa: E731
    C1 = sym(W.T @ U) - sym(np.outer(e3, P))
    C2 = sym(W.T @ J @ U) - sym(np.outer(e3, Q))
    return C1, C2, Z, cond


def intersect_conics(C1: np.ndarray, C2: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    """Real common points (x, y) of two conics f̂ᵀ C f̂ = 0: hidden-variable resultant eigenproblem."""
    from scipy.linalg import eig

    # a generic fixed rotation keeps both y² coefficients away from zero (Sylvester needs one)
    g = 0.6180339887
    H = np.array([[math.cos(g), -math.sin(g), 0.0], [math.sin(g), math.cos(g), 0.0], [0.0, 0.0, 1.0]])
    Cs = [H.T @ C @ H for C in (C1, C2)]

    def coeffs(C):  # in y: a y² + (b1 x + b0) y + (c2 x² + c1 x + c0)
        return C[1, 1], (2 * C[0, 1], 2 * C[1, 2]), (C[0, 0], 2 * C[0, 2], C[2, 2])

    S = np.zeros((3, 4, 4))  # S0, S1, S2
    for r, C in enumerate(Cs):
        a, (b1, b0), (c2, c1, c0) = coeffs(C)
        for sh in (0, 1):
            i = 2 * r + sh
            S[0, i, sh], S[0, i, sh + 1], S[0, i, sh + 2] = a, b0, c0
            S[1, i, sh + 1], S[1, i, sh + 2] = b1, c1
            S[2, i, sh + 2] = c2
    I, Zr = np.eye(4), np.zeros((4, 4))
    Al = np.block([[Zr, I], [-S[0], -S[1]]])
    Bl = np.block([[I, Zr], [Zr, S[2]]])
    w, V = eig(Al, Bl, homogeneous_eigvals=True)
    alpha, beta = w
    out = []
    for k in range(8):
        if abs(beta[k]) <= 1e-12 * abs(alpha[k]) or abs(beta[k]) == 0:
            continue  # infinite eigenvalue: a point at infinity, not a pivot
        x = alpha[k] / beta[k]
        if abs(x.imag) > 1e-5 * (1 + abs(x.real)):
            continue
        v = V[:4, k]
        ratios = [(v[i], v[i + 1]) for i in range(3)]
        num, den = max(ratios, key=lambda t: abs(t[1]))
        if den == 0:
            continue
        y = num / den
        if abs(y.imag) > 1e-5 * (1 + abs(y.real)):
            continue
        pt = _polish(Cs, np.array([x.real, y.real]))
        if pt is not None:
            out.append(pt)
    pts = np.array(out).reshape(-1, 2)
    # dedupe (double roots, conjugate pairs at a tangency collapse)
    uniq = []
    for p in pts:
        if all(np.hypot(*(p - q)) > 1e-7 * (1 + np.hypot(*p)) for q in uniq):
            uniq.append(p)
    res = np.array(uniq).reshape(-1, 2)
    return (H[:2, :2] @ res.T).T if len(res) else res


def _polish(Cs, p, iters: int = 6):
    for _ in range(iters):
        ph = np.r_[p, 1.0]
        F = np.array([ph @ C @ ph for C in Cs])
        Jm = np.array([2 * (C @ ph)[:2] for C in Cs])
        try:
            step = np.linalg.solve(Jm, F)
        except np.linalg.LinAlgError:
            break
        p = p - step
        if np.hypot(*step) <= 1e-15 * (1 + np.hypot(*p)):
            break
    ph = np.r_[p, 1.0]
    scale = max(np.abs(Cs[0]).max(), np.abs(Cs[1]).max()) * (1 + p @ p)
    F = max(abs(ph @ C @ ph) for C in Cs)
    return p if F <= 1e-6 * scale else None


def solve_four_rows(rows: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """All real (w, u) satisfying four rows of (D2) exactly (0, 2 or 4 of them)."""
    C1, C2, Z, _ = _conics(rows)
    pts = intersect_conics(C1, C2)
    out = []
    for f in pts:
        z = Z @ np.r_[f, 1.0]
        w, u = z[:2], z[2:]
        # Newton on the original 4 bilinear equations (square system in (w, u)): exactness to rounding
        for _ in range(3):
            r = row_residual(rows, w, u)
            Jw = rows[:, :1] * u + rows[:, 1:2] * (J @ u) + rows[:, 2:4]
            Ju = rows[:, :1] * w + rows[:, 1:2] * (J.T @ w) + rows[:, 4:6]
            try:
                step = np.linalg.solve(np.c_[Jw, Ju], r)
            except np.linalg.LinAlgError:
                break
            w, u = w - step[:2], u - step[2:]
        out.append((w, u))
    return out


# --------------------------------------------------------------------------- public solvers on poses

def _normalise(poses: np.ndarray):
    c0 = poses[:, :2].mean(0)
    s = float(np.max(np.hypot(*(poses[:, :2] - c0).T)))
    s = s if s > 0 else 1.0
    q = poses.copy()
    q[:, :2] = (poses[:, :2] - c0) / s
    return q, c0, s


def burmester_pairs(poses) -> list[Dyad]:
    """All real Burmester point pairs of five poses (x, y, θ rad): 0, 2 or 4 dyads, exact."""
    poses = np.asarray(poses, float)
    if len(poses) != 5:
        raise ValueError("Burmester point pairs need exactly five poses")
    q, c0, s = _normalise(poses)
    sols = solve_four_rows(dyad_rows(q))
    dyads = [Dyad(c0 + s * w, c0 + s * u) for w, u in sols]
    return [dy for dy in dyads if dy.length > 1e-9 * s]


def four_pose_curves(poses, n_lines: int = 360) -> dict:
    """Centre-point and circle-point curves of four poses, traced through the pole P12; and the poles."""
    poses = np.asarray(poses, float)
    if len(poses) != 4:
        raise ValueError("the centre- and circle-point curves are of four poses")
    rows = dyad_rows(poses)
    pl = poles(poses)
    base = next((pl[k] for k in ("12", "13", "14", "23", "24", "34") if pl[k] is not None), None)
    if base is None:
        raise ValueError("all four poses are translations of one another: the curves are at infinity")
    _, pts = trace_center_curve(rows, base, n_lines)
    w = pts.reshape(-1, 2)
    ok = np.all(np.isfinite(w), axis=1)
    u = np.full_like(w, np.nan)
    u[ok] = circle_of_center(rows, w[ok])
    return {"rows": rows, "poles": pl, "center": pts, "circle": u.reshape(pts.shape),
            "quadrilateral": ["12", "23", "34", "14"]}


def _check_poses(poses: np.ndarray):
    for i in range(1, len(poses)):
        if np.allclose(poses[i], poses[0], atol=1e-12 * (1 + np.abs(poses[0]).max())):
            raise InputError(f"pose {i + 1} repeats pose 1", f"{FIELD}.{i}")


def guidance_dyads(poses: np.ndarray, synthesis) -> tuple[list[Dyad], dict]:
    """The dyads the poses and free choices give, and extra report keys."""
    n = len(poses)
    rows = dyad_rows(poses)
    circ = None if synthesis.circle_points_um is None else np.asarray(synthesis.circle_points_um, float)
    cent = None if synthesis.center_points_um is None else np.asarray(synthesis.center_points_um, float)
    extra: dict = {}
    if n == 5:
        if circ is not None or cent is not None:
            raise InputError("five poses fix the Burmester points: give no free choices",
                             "synthesis.circle_points_um" if circ is not None else "synthesis.center_points_um")
        try:
            return burmester_pairs(poses), extra
        except ValueError as exc:
            raise InputError(str(exc), FIELD) from None
    if n == 2:
        if circ is None or cent is None:
            raise InputError("two poses: give circle_points_um (moving pivots at pose 1) and center_points_um "
                             "(fixed-pivot locations, snapped onto each perpendicular bisector)",
                             "synthesis.circle_points_um" if circ is None else "synthesis.center_points_um")
        _pairs_match(circ, cent)
        out = []
        for u, wg in zip(circ, cent):
            A, rhs = w_system(rows, u)
            out.append(Dyad(project_on_line(A[0], rhs[0], wg), u))
        return out, extra
    if n == 3:
        if (circ is None) == (cent is None):
            raise InputError("three poses: give either circle_points_um or center_points_um (not both)",
                             "synthesis.circle_points_um")
        try:
            if circ is not None:
                return [Dyad(center_from_circle(rows, u), u) for u in circ], extra
            return [Dyad(w, circle_from_center(rows, w)) for w in cent], extra
        except ValueError as exc:
            raise InputError(str(exc), "synthesis.circle_points_um" if circ is not None
                             else "synthesis.center_points_um") from None
    # n == 4
    try:
        curves = four_pose_curves(poses)
    except ValueError as exc:
        raise InputError(str(exc), FIELD) from None
    extra["curves"] = _curves_report(curves)
    if circ is not None:
        raise InputError("four poses: give center_points_um (each snapped onto the centre-point curve)",
                         "synthesis.circle_points_um")
    if cent is None:
        return [], extra
    out = []
    for i, wg in enumerate(cent):
        try:
            w = snap_center(rows, wg)
        except ValueError as exc:
            raise InputError(str(exc), f"synthesis.center_points_um.{i}") from None
        u = circle_of_center(rows, w[None])[0]
        if not np.all(np.isfinite(u)):
            raise InputError("this centre point's circle point is at infinity", f"synthesis.center_points_um.{i}")
        out.append(Dyad(w, u))
    extra["center_points_snapped_um"] = [float(np.hypot(*(d.center - g))) for d, g in zip(out, cent)]
    return out, extra


def _pairs_match(circ, cent):
    if len(circ) != len(cent):
        raise InputError("give as many center_points_um as circle_points_um", "synthesis.center_points_um")


def _curves_report(c: dict) -> dict:
    def poly(pts):
        # the two intersection families of the line pencil, each a polyline (None breaks the line)
        out = []
        for k in range(pts.shape[1]):
            line = [[float(x), float(y)] if np.isfinite(x) and np.isfinite(y) else None for x, y in pts[:, k]]
            out.append(line)
        return out
    return {"center": poly(c["center"]), "circle": poly(c["circle"]),
            "poles_um": {k: (None if v is None else [float(v[0]), float(v[1])]) for k, v in c["poles"].items()},
            "pole_quadrilateral": c["quadrilateral"]}


# --------------------------------------------------------------------------- candidates -> ranked four-bars

def rank_fourbars(poses: np.ndarray, dyads: list[Dyad], point: np.ndarray, synthesis, exclude=()) -> list[dict]:
    """Every pair of dyads as a four-bar (the better of its two input choices), analysed and ranked."""
    cands = []
    min_mu = synthesis.min_transmission_deg
    max_rot = synthesis.max_joint_rotation_deg
    for i, k in itertools.combinations(range(len(dyads)), 2):
        if (i, k) in exclude:
            continue
        if np.hypot(*(dyads[i].center - dyads[k].center)) <= 1e-9 * max(dyads[i].length, dyads[k].length):
            continue  # one fixed pivot: no four-bar
        best = None
        for a, b in ((i, k), (k, i)):
            best = _better(best, candidate(poses, dyads, a, b, point, min_mu, max_rot))
        cands.append(best)
    cands.sort(key=lambda c: c["key"])
    return cands


def candidate(poses, dyads, a, b, point, min_mu, max_rot) -> dict:
    """One four-bar from dyads a (input) and b (output): configurations, analysis, checks, rank key."""
    confs = fourbar_configurations(poses, dyads[a], dyads[b], point)
    Ls = np.array([c["L"] for c in confs])
    Es = np.array([c["E"] for c in confs])
    res, drive, cks = an.judge(dyads[a].center, dyads[b].center, Ls, Es, min_mu, max_rot, coupler_points=point)
    key = an.rank_key(cks, res)
    return {"input": a, "output": b, "analysis": res, "checks": cks, "confs": confs, "key": key, "drive": drive}


def _better(x, y):
    return y if x is None or y["key"] < x["key"] else x


def fourbars_report(cands: list[dict]) -> list[dict]:
    return [an.entry(rank + 1, (c["input"], c["output"]), c["analysis"], c["checks"], c["drive"])
            for rank, c in enumerate(cands)]


def fourbar_prb(confs: list[dict], res=None):
    """The chosen four-bar as a PRB linkage, the guided point P on its coupler, with the tracked motion."""
    moves = an.motion(res, confs[0]["D"], confs[0]["M"]) if res is not None else []
    return fourbar.prb(confs, point="P", motion=moves)

def pose_array(synthesis) -> np.ndarray:
    return np.array([[p.x_um, p.y_um, math.radians(p.angle_deg)] for p in synthesis.poses])


def _base_report(poses: np.ndarray, dyads: list[Dyad], extra: dict) -> dict:
    report: dict = {"poses": len(poses), "dyads": [d.report(poses) for d in dyads], **extra}
    report.setdefault("poles_um", {k: (None if v is None else [float(v[0]), float(v[1])])
                                   for k, v in poles(poses).items()})
    return report


def _result(poses, dyads: list[Dyad], cands: list[dict], report: dict, checks: list) -> KinematicsResult:
    """The KinematicsResult of the first of the ranked four-bars `cands` (made of `dyads`)."""
    err = max(d.length_error(poses) for d in dyads)
    checks = [check("dyad-lengths", err <= 1e-9, f"every dyad keeps its length at every pose to {err:.2g} "
                    "(relative)")] + checks
    report["fourbars"] = fourbars_report(cands)
    best = cands[0]
    report["chosen"] = 0
    report["driving_dyad"] = None if best["drive"] is None else best["drive"].report()
    prb = fourbar_prb(best["confs"], res=best["analysis"])
    return KinematicsResult(method="burmester-finite", prb=prb, report=report, checks=checks + best["checks"])


def synthesize(topology, mechanism, synthesis) -> KinematicsResult:
    """The best four-bar: the spec's free choices when they fix the dyads, else the search's first."""
    poses = pose_array(synthesis)
    _check_poses(poses)
    n = len(poses)
    if searched(synthesis, n):
        return candidates(topology, mechanism, synthesis)[0]
    dyads, extra = guidance_dyads(poses, synthesis)
    report = _base_report(poses, dyads, extra)
    if n == 5:
        report["burmester_pairs"] = len(dyads)
        _enough_pairs(dyads)
    if len(dyads) < 2:
        raise InputError("a four-bar needs two dyads: give two free choices", "synthesis.center_points_um")
    cands = rank_fourbars(poses, dyads, poses[:, :2], synthesis)
    if not cands:
        raise InputError("all dyads share one fixed pivot: no four-bar", FIELD)
    return _result(poses, dyads, cands, report, [])


def _enough_pairs(dyads):
    if len(dyads) < 2:
        raise InputError(f"these five poses have {len(dyads)} real Burmester point pairs: no four-bar guides "
                         "the body through them exactly (move a pose, or use four)", FIELD)


def searched(synthesis, n: int) -> bool:
    """Whether memsyn searches the pivots: 2 poses without both free choices, 3 poses without either,
    4 poses always (given centre points are a preference, snapped onto the centre-point curve)."""
    circ, cent = synthesis.circle_points_um, synthesis.center_points_um
    if n == 2:
        return circ is None or cent is None
    if n == 3:
        return circ is None and cent is None
    return n == 4


# --------------------------------------------------------------------------- the search of the free pivots

def candidates(topology, mechanism, synthesis) -> list[KinematicsResult]:
    """Every four-bar the spec's free choices allow, ranked best first (memsyn_cli.kinematics.pivot_search):
    2-3 poses without pivots: exact dyads at the lattice centres of the pivot region; 4 poses: dyads on the
    centre-point curve (the given centre points, snapped, rank first); 5 poses: every Burmester pair."""
    from memsyn_cli.kinematics import pivot_search as ps

    poses = pose_array(synthesis)
    _check_poses(poses)
    n = len(poses)
    if not searched(synthesis, n) and n != 5:
        return [synthesize(topology, mechanism, synthesis)]
    prefer: list[Dyad] = []
    if n == 4:
        dyads, prefer, extra = _curve_dyads(poses, synthesis)
    elif n == 5:
        dyads, extra = guidance_dyads(poses, synthesis)
        extra["burmester_pairs"] = len(dyads)
        _enough_pairs(dyads)
    else:
        dyads, extra = _lattice_dyads(poses, synthesis)
    r = extra.get("search", {}).get("region_radius_um") or ps.region(poses, synthesis.pivot_region)[1]
    pairs = ranked_pairs(poses, prefer + dyads, poses[:, :2], synthesis, r, first=len(prefer))
    if not pairs:
        raise InputError("no four-bar: every pair of dyads shares its fixed pivot", FIELD)
    out = []
    for rank, (cand, pair) in enumerate(pairs):
        rep = _base_report(poses, list(pair), extra)
        rep["candidate"] = {"rank": rank + 1, "measures": cand["measures"], "freedoms": freedoms(pair)}
        moved = _moved_check(extra) if rank == 0 and prefer else []
        out.append(_result(poses, list(pair), [{**cand, "input": 0, "output": 1}], rep, moved))
    return out


def freedoms(pair) -> dict:
    """What the search chose: the pivots (input dyad first) and the moving pivots at the first pose."""
    return {"center_points_um": [[float(v) for v in d.center] for d in pair],
            "circle_points_um": [[float(v) for v in d.circle] for d in pair]}


def ranked_pairs(poses, dyads: list[Dyad], point, synthesis, r: float, first: int = 0, pairs=None):
    """Every pair of dyads, each way round, as an analysed four-bar, sorted: passing first, fewer failed
    checks, then the pivot search's score. Pairs within the first `first` dyads (the spec's preferred
    pivots) rank before all others."""
    from memsyn_cli.kinematics import pivot_search as ps

    out = []
    for i, k in pairs if pairs is not None else itertools.combinations(range(len(dyads)), 2):
        tiny = 1e-9 * max(dyads[i].length, dyads[k].length)
        if min(np.hypot(*(dyads[i].center - dyads[k].center)), np.hypot(*(dyads[i].circle - dyads[k].circle))) <= tiny:
            continue  # one fixed pivot (no ground link) or one moving pivot (no coupler): no four-bar
        for a, b in ((i, k), (k, i)):
            cand = candidate(poses, dyads, a, b, point, synthesis.min_transmission_deg,
                             synthesis.max_joint_rotation_deg)
            m = ps.measures(cand["analysis"], dyads[a].center, dyads[b].center)
            m["score"] = ps.score(m, r)
            cand["measures"] = m
            cand["key"] = (not (a < first and b < first), *cand["key"][:2], m["score"])
            out.append((cand, (dyads[a], dyads[b])))
    out.sort(key=lambda t: t[0]["key"])
    return out


def _lattice_dyads(poses: np.ndarray, synthesis) -> tuple[list[Dyad], dict]:
    """2-3 poses: an exact dyad for every lattice centre of the pivot region; the best DYADS_KEPT kept."""
    from memsyn_cli.kinematics import pivot_search as ps

    given = synthesis.circle_points_um
    prefer = list(given or ()) + list(synthesis.center_points_um or ())  # 2 poses: the given pivots inside too
    c, r = ps.region(poses, synthesis.pivot_region, prefer)
    rows = dyad_rows(poses)
    W, h = ps.lattice(c, r)
    cent = synthesis.center_points_um
    if len(poses) == 2 and given is not None:  # each given circle point: its centre on its bisector, sampled
        pairs = [(w, np.asarray(u, float)) for u in given for w in _on_line(*w_system(rows, u), c, r, h)]
        how = f"the given circle points; centres every {h:g} µm along each one's bisector inside the region"
    elif len(poses) == 2 and cent is not None:  # each given centre: its circle point on a line, sampled
        pairs = [(np.asarray(w, float), u) for w in cent for u in _on_line(*u_system(rows, w), c, r, h)]
        how = f"the given centres; circle points every {h:g} µm along each one's circle-point line inside the region"
    elif len(poses) == 2:
        pairs = [(w, _circle_near(rows, w, poses[0, :2])) for w in W]
        how = (f"centres on a lattice of round coordinates (step {h:g} µm) inside the region; each circle point "
               "the one of its line nearest the guided point")
    else:
        pairs = [(w, _circle_or_none(rows, w)) for w in W]
        how = (f"centres on a lattice of round coordinates (step {h:g} µm) inside the region; each circle point "
               "exactly, by the 2x2 linear solve")
    scored = [(ps.dyad_score(poses, dy, r), dy) for dy in (Dyad(w, u) for w, u in pairs if u is not None)
              if dy.length >= h]
    kept = ps.keep_dyads(scored, ps.KEEP_SPACING * r)
    return kept, {"search": {"region_center_um": [float(v) for v in c], "region_radius_um": r, "lattice_step_um": h,
                             "dyads_sampled": len(scored), "dyads_kept": len(kept), "how": how}}


def _circle_or_none(rows, w):
    try:
        return circle_from_center(rows, w)
    except ValueError:
        return None


def _circle_near(rows, w, p):
    """2 poses, centre w: the circle points lie on a line (one row of the u-form); the one nearest p."""
    A, rhs = u_system(rows, w)
    return None if A[0] @ A[0] == 0 else project_on_line(A[0], rhs[0], p)


def _on_line(A, rhs, c, r: float, h: float) -> list[np.ndarray]:
    """2 poses: the points of the line A[0]·x = rhs[0] (one row of (D2): the bisector of a given circle point,
    or the circle-point line of a given centre) inside the disc (c, r), every h from the foot of the
    perpendicular from c."""
    foot = project_on_line(A[0], rhs[0], c)
    d = float(np.hypot(*(foot - c)))
    if d > r:
        return []
    t_hat = np.array([-A[0, 1], A[0, 0]]) / np.hypot(*A[0])
    half = math.sqrt(r * r - d * d)
    return [foot + k * h * t_hat for k in range(-int(half // h), int(half // h) + 1)]


def _curve_dyads(poses: np.ndarray, synthesis) -> tuple[list[Dyad], list[Dyad], dict]:
    """4 poses: dyads at points of the centre-point curve inside the pivot region (the traced points, spread
    by the lattice spacing), and the given centre points snapped onto it (the spec's preference)."""
    from memsyn_cli.kinematics import pivot_search as ps

    if synthesis.circle_points_um is not None:
        raise InputError("four poses: give center_points_um (each snapped onto the centre-point curve)",
                         "synthesis.circle_points_um")
    prefer, extra = [], {}
    if synthesis.center_points_um is not None:
        prefer, extra = guidance_dyads(poses, synthesis)
    else:
        try:
            extra["curves"] = _curves_report(four_pose_curves(poses))
        except ValueError as exc:
            raise InputError(str(exc), FIELD) from None
    c, r = ps.region(poses, synthesis.pivot_region, [d.center for d in prefer])
    rows = dyad_rows(poses)
    pts = np.array([p for line in extra["curves"]["center"] for p in line if p is not None], float).reshape(-1, 2)
    if synthesis.pivot_region.radius_um is None and len(pts):  # the curve may pass far from the poses (near-
        r = max(r, 2.0 * float(np.min(np.hypot(*(pts - c).T))))  # translations: poles far off): reach it
    pts = pts[np.hypot(*(pts - c).T) <= r]
    h = ps.nice_step(r / ps.LATTICE_STEPS)
    scored = []
    if len(pts):
        U = circle_of_center(rows, pts)
        for w, u in zip(pts, U):
            if np.all(np.isfinite(u)):
                w = snap_center(rows, w)  # the traced point, polished onto the cubic
                dy = Dyad(w, circle_of_center(rows, w[None])[0])
                if np.all(np.isfinite(dy.circle)) and dy.length >= h:
                    scored.append((ps.dyad_score(poses, dy, r), dy))
    kept = ps.keep_dyads(scored, ps.KEEP_SPACING * r)
    extra["search"] = {"region_center_um": [float(v) for v in c], "region_radius_um": r, "spacing_um": 1.5 * h,
                       "dyads_sampled": len(scored), "dyads_kept": len(kept),
                       "how": "points of the centre-point curve (traced exactly, line by line through a pole) "
                              "inside the region (grown to twice the curve's nearest distance when the default "
                              "holds none of it), snapped onto the cubic; each circle point the null vector of M(w)"}
    return kept, prefer, extra


def _moved_check(extra: dict) -> list:
    """4 poses with given centre points: how far each was moved onto the centre-point curve, as a check's text."""
    moved = extra.get("center_points_snapped_um")
    if not moved:
        return []
    return [check("pivots-moved", True, "the given fixed pivots are not on the four poses' centre-point curve: "
                  "moved onto it by " + ", ".join(f"{m:.3g} µm" for m in moved)
                  + " (kinematics.center_points_snapped_um; guidance.png draws both)")]


def carried_pose(inp: Dyad, out: Dyad, frame0, phi: float):
    """The body frame (x, y, θ) when the crank inp turns to the world angle phi: the coupler L-E closed on
    the branch of the first configuration, the frame carried rigidly from frame0 (body at its first pose);
    None where the loop does not close."""
    from memsyn_cli.kinematics.fourbar import branch_of, circle_intersections

    D, L0, E0, M = inp.center, inp.circle, out.circle, out.center
    L = D + inp.length * np.array([math.cos(phi), math.sin(phi)])
    both = circle_intersections(L, float(np.hypot(*(E0 - L0))), M, out.length)
    if both is None:
        return None
    E = next(e for e in both if branch_of(L, e, M) == branch_of(L0, E0, M))
    a = math.atan2(*(E - L)[::-1]) - math.atan2(*(E0 - L0)[::-1])
    o = L + np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]) @ (np.asarray(frame0[:2]) - L0)
    return np.array([o[0], o[1], frame0[2] + a])


def _crank_angle(d: Dyad, pose0, pose) -> float:
    R, dd = displacements(np.array([pose0, pose]))
    L = apply(R, dd, d.circle)[1] - d.center
    return math.atan2(L[1], L[0])


def _nearest_pose(inp: Dyad, out: Dyad, frame0, target, lo: float, hi: float, unit: float):
    """The body frame nearest `target` (positions over unit µm, angles in rad) as the crank turns over [lo, hi]."""
    from scipy.optimize import minimize_scalar

    def cost(phi):
        q = carried_pose(inp, out, frame0, phi)
        return math.inf if q is None else float(np.hypot(*(q[:2] - target[:2])) ** 2 / unit ** 2
                                                + (q[2] - target[2]) ** 2)
    a, b = min(lo, hi), max(lo, hi)
    r = minimize_scalar(cost, bounds=(a, b), method="bounded", options={"xatol": 1e-12 * (1 + abs(b - a))})
    return carried_pose(inp, out, frame0, float(r.x))


def exact_subset(n: int, reference: int) -> list[int]:
    """The poses a refit passes exactly with its pivots fixed: all of up to three; else the first, the
    reference and the last (the others are then where the linkage takes the body nearest them)."""
    return list(range(n)) if n <= 3 else sorted({0, reference, n - 1})


def refit(synthesis, poses: np.ndarray, centers, circles, reference: int, unit: float) -> KinematicsResult:
    """The four-bar through moved poses with the same fixed pivots, input and output kept (compensation):
    exact through `exact_subset` (2 poses: the circle point of its line nearest the old one; 3: by the 2x2
    solve), every other pose at the linkage's body frame nearest it. Fixing the pivots keeps the linkage
    continuous in the targets: re-snapping them onto a moved 4-pose centre-point curve moves them by
    hundreds of µm for a 0.1 µm change of a pose when the poses are close."""
    n = len(poses)
    sub = exact_subset(n, reference)
    rows = dyad_rows(poses[sub])
    try:
        dyads = [Dyad(w, _circle_near(rows, w, u) if len(sub) == 2 else circle_from_center(rows, w))
                 for w, u in zip(np.asarray(centers, float), np.asarray(circles, float))]
    except ValueError as exc:
        raise InputError(str(exc), FIELD) from None
    actual = poses.copy()
    for k in range(n):
        if k in sub:
            continue
        lo_k, hi_k = max(j for j in sub if j < k), min(j for j in sub if j > k)
        lo, hi = (_crank_angle(dyads[0], poses[0], poses[j]) for j in (lo_k, hi_k))
        hi = lo + math.remainder(hi - lo, 2 * math.pi)
        q = _nearest_pose(dyads[0], dyads[1], poses[0], poses[k], lo, hi, unit)
        if q is None:
            raise InputError(f"the refitted linkage does not reach pose {k + 1}", FIELD)
        actual[k] = q
    cand = candidate(actual, dyads, 0, 1, actual[:, :2], synthesis.min_transmission_deg,
                     synthesis.max_joint_rotation_deg)
    rep = _base_report(actual, dyads, {"refit": {"exact_poses": [k + 1 for k in sub],
                                                 "poses": [[float(x), float(y), math.degrees(t)] for x, y, t in actual]}})
    return _result(actual, dyads, [{**cand, "input": 0, "output": 1}], rep, [])


def centre_samples(rows: np.ndarray, c: np.ndarray, r: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """Exact (centre, circle point) solutions of rows of (D2) with the centre in the disc (c, r): two rows
    (three positions): every lattice centre (memsyn_cli.kinematics.pivot_search.lattice), its circle point by
    the 2x2 solve; three rows (four): the points of their centre-point cubic, traced line by line through
    one of its points (the disc's centre snapped onto it), each snapped, its circle point the null vector."""
    from memsyn_cli.kinematics import pivot_search as ps

    if len(rows) == 2:
        W, _ = ps.lattice(c, r)
        return [(w, u) for w in W if (u := _circle_or_none(rows, w)) is not None]
    try:
        _, pts = trace_center_curve(rows, snap_center(rows, c))
    except ValueError:
        return []
    pts = pts.reshape(-1, 2)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    out = []
    for w in pts[np.hypot(*(pts - c).T) <= r]:
        w = snap_center(rows, w)
        u = circle_of_center(rows, w[None])[0]
        if np.all(np.isfinite(u)):
            out.append((w, u))
    return out
