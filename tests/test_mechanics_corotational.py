"""The co-rotational Newton solver against closed forms: pure couple (an arc), the Bisshopp–Drucker
elastica, an axial bar (u = PL/EA, N = P), the roll-up at M = 2πEI/L; plus its consistency with
the linear compliance and the exact pure-couple solution of a curved hinge."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from memsyn_cli.mechanics import beam as B
from memsyn_cli.mechanics import corotational as cr
from memsyn_cli.mechanics import elastica, linear, materials, poles
from memsyn_cli.spec.material import MaterialSpec

MAT = materials.resolve(MaterialSpec(E_GPa=169.0, G_GPa=79.6))
D = 50.0


def test_bisshopp_drucker_published_values():
    """Bisshopp & Drucker (1945) as tabulated by Mattiasson (IJNME 17, 1981): α = PL²/EI."""
    phi0, y, x = elastica.bisshopp_drucker(1.0)
    assert (y, 1 - x, phi0) == pytest.approx((0.30172, 0.05643, 0.46135), abs=6e-6)
    phi0, y, x = elastica.bisshopp_drucker(10.0)
    assert (y, 1 - x, phi0) == pytest.approx((0.81061, 0.55500, 1.43029), abs=6e-6)


@pytest.mark.parametrize("alpha", [0.5, 3.0, 10.0])
def test_bisshopp_drucker_against_a_bvp(alpha):
    """Independent: EI φ'' = -P cos φ, φ(0) = 0, φ'(1) = 0 (L = 1, EI = 1), then integrate the shape."""
    def f(s, yv):
        phi, k, x, y = yv
        return np.vstack([k, -alpha * np.cos(phi), np.cos(phi), np.sin(phi)])

    def bc(ya, yb):
        return np.array([ya[0], yb[1], ya[2], ya[3]])

    s = np.linspace(0, 1, 50)
    guess = np.vstack([alpha * (s - s**2 / 2) * 0.5, alpha * (1 - s) * 0.5, s, 0 * s])
    sol = solve_bvp(f, bc, s, guess, tol=1e-10, max_nodes=100000)
    assert sol.success
    phi_tip, _, x_tip, y_tip = sol.y[:, -1]
    p0, y, x = elastica.bisshopp_drucker(alpha)
    assert (p0, y, x) == pytest.approx((phi_tip, y_tip, x_tip), abs=1e-7)


def test_howell_prbm_characteristic_radius():
    """Howell's PRBM: the elastica tip stays within ~0.5 % of a circle of radius γL, γ = 0.8517,
    about (1 - γ)L, for tip angles of the pseudo-rigid link up to about 64° (Howell 2001)."""
    gamma = 0.8517
    for alpha in np.linspace(0.2, 9.0, 12):
        p0, y, x = elastica.bisshopp_drucker(alpha)
        Theta = math.atan2(y, x - (1 - gamma))
        if math.degrees(Theta) <= 64.3:
            r = math.hypot(x - (1 - gamma), y)
            assert abs(r - gamma) <= 0.005


@pytest.mark.parametrize("alpha", [1.0, 10.0])
def test_elastica_second_order(alpha):
    exact = elastica.bisshopp_drucker(alpha)
    errs = []
    for n in (16, 32, 64):
        res = cr.solve(cr.straight_mesh(1.0, n, 1.0, 1e9), (0.0, alpha, 0.0), steps=10)
        assert res.converged
        ux, uy, th = res.steps[-1].tip
        errs.append(max(abs(th - exact[0]), abs(uy - exact[1]), abs(1 + ux - exact[2])))
    assert errs[-1] < 2e-5 * max(1.0, alpha / 3)
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.15)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.15)


@pytest.mark.parametrize("angle", [0.0, 0.5236, 2.0])
@pytest.mark.parametrize("P", [40.0, -25.0])
def test_axial_bar(angle, P):
    """u = PL/EA along the bar and N = P in every element (catches a wrong axial stiffness)."""
    L, EA, EI = 200.0, 2.0e6, 3.0e7
    m = cr.straight_mesh(L, 7, EI, EA, angle=angle)
    F = P * np.array([math.cos(angle), math.sin(angle)])
    res = cr.solve(m, (F[0], F[1], 0.0), steps=2)
    st = res.steps[-1]
    assert st.tip[:2] == pytest.approx(P * L / EA * np.array([math.cos(angle), math.sin(angle)]), rel=1e-10, abs=1e-14)
    assert st.N == pytest.approx(np.full(7, P), rel=1e-10)
    assert st.tip[2] == pytest.approx(0.0, abs=1e-14)


def test_pure_couple_straight_is_a_circle():
    L, EI, M = 100.0, 1.0e4, 150.0
    m = cr.straight_mesh(L, 40, EI, 1e8)
    st = cr.solve(m, (0.0, 0.0, M), steps=5).steps[-1]
    assert st.tip[2] == pytest.approx(M * L / EI, rel=1e-12)
    assert st.u[:, 2] == pytest.approx(M * np.linspace(0, L, 41) / EI, rel=1e-12, abs=1e-15)
    # Nodes are concyclic exactly (a regular inscribed polygon), about (0, EI/M) for the inextensible limit.
    X = m.X + st.u[:, :2]
    A = np.c_[2 * X, np.ones(len(X))]
    cx, cy, c = np.linalg.lstsq(A, (X**2).sum(1), rcond=None)[0]
    r = np.hypot(X[:, 0] - cx, X[:, 1] - cy)
    assert np.ptp(r) <= 1e-9 * r.mean()
    assert r.mean() == pytest.approx(EI / M, rel=2e-4)  # chord vs arc: O(h²)
    assert np.all(np.abs(st.N) < 1e-6) and np.allclose(st.M1, -st.M2)


def test_roll_up_full_circle():
    L, EI = 100.0, 1.0e4
    res = cr.solve(cr.straight_mesh(L, 64, EI, 1e8), (0.0, 0.0, elastica.rollup_moment(EI, L)), steps=16)
    assert res.converged
    ux, uy, th = res.steps[-1].tip
    assert th == pytest.approx(2 * math.pi, rel=1e-12)
    assert math.hypot(L + ux, uy) <= 1e-9 * L  # back on the clamp


def test_tangent_is_consistent():
    """The banded tangent, in both layouts the solver uses (pbsv's upper band, gbsv's general band), is
    the central-difference derivative of the internal forces, and symmetric."""
    b = B.arc((0, 0), 100.0, -90, 200, 5.0, D, MAT)
    model = cr._Model(cr.mesh(b, 12, shear=True))
    rng = np.random.default_rng(3)
    U = np.r_[np.zeros((1, 3)), rng.normal(size=(12, 3)) * [5.0, 5.0, 0.4]]
    _, _, _, (upper, ab) = model.forces(U, True)
    n = model.ndof
    K = np.zeros((n, n))
    for j in range(n):
        for i in range(max(0, j - 5), min(n, j + 6)):
            K[i, j] = ab[10 + i - j, j]  # gbsv layout: 2 kl + ku + i - j
    for j in range(n):
        for i in range(max(0, j - 5), j + 1):
            assert upper[5 + i - j, j] == pytest.approx(K[i, j], rel=1e-12, abs=1e-12 * np.abs(K).max())  # kd + i - j
    h = 1e-6
    Kfd = np.empty((n, n))
    for j in range(n):
        Up, Um = U.copy(), U.copy()
        Up[1:].flat[j] += h
        Um[1:].flat[j] -= h
        Kfd[:, j] = (model.forces(Up, False)[0] - model.forces(Um, False)[0]) / (2 * h)
    assert np.abs(K - Kfd).max() <= 1e-6 * np.abs(Kfd).max()
    assert K == pytest.approx(K.T, abs=1e-9 * np.abs(K).max())  # conservative dead loads


@pytest.mark.parametrize("shear", [False, True])
def test_small_loads_match_linear_compliance(shear):
    b = B.arc((0, 0), 100.0, -90, 180, 5.0, D, MAT)
    C = linear.compliance(b, shear=shear)
    for wrench in ([1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-1]):
        errs = []
        for n in (32, 64):
            tip = cr.solve(cr.mesh(b, n, shear=shear), wrench, steps=1).steps[-1].tip
            ref = C @ wrench
            errs.append(np.abs(tip - ref).max() / np.abs(ref).max())
        assert errs[1] < 2e-3 and errs[0] / errs[1] > 3.0


def test_semicircle_couple_matches_exact_large_deflection():
    """FE poles of the seed's hinge up to ~20° converge (second order) on the exact ones."""
    b = B.arc((0, 0), 100.0, -90, 180, 5.0, D, MAT)
    Ms = np.linspace(1e4, 1e5, 10)
    ex = elastica.pure_couple(b, Ms)
    ep = poles.finite_poles(b.end, ex.displacement, ex.rotation)
    errs = []
    for n in (16, 32, 64):
        res = cr.solve(cr.mesh(b, n), (0.0, 0.0, Ms[-1]), factors=Ms / Ms[-1])
        tip = np.array([s.tip for s in res.steps])
        fp = poles.finite_poles(b.end, tip[:, :2], tip[:, 2])
        errs.append(np.hypot(*(fp - ep).T).max())
        # Rotation is exact for the polygon: M Σ l0 / EI.
        l0 = np.hypot(*np.diff(cr.mesh(b, n).X, axis=0).T).sum()
        assert tip[:, 2] == pytest.approx(Ms * l0 / (169e3 * D * 125 / 12), rel=1e-11)
    assert errs[-1] < 0.02
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.1) and errs[1] / errs[2] == pytest.approx(4.0, rel=0.1)


def test_step_cutting_reaches_a_hard_load():
    """One load step straight to a 2π roll-up needs step cutting; the result is the same."""
    L, EI = 100.0, 1.0e4
    res = cr.solve(cr.straight_mesh(L, 32, EI, 1e8), (0.0, 0.0, elastica.rollup_moment(EI, L)), steps=1)
    assert res.converged
    assert res.steps[-1].tip[2] == pytest.approx(2 * math.pi, rel=1e-12)


def test_polyline_corner_couple_matches_exact():
    """An L-shaped beam: the FE (corner on a node) converges on the exact couple solution."""
    b = B.polyline([(0, 0), (120, 0), (120, 90)], [5.0, 3.5], D, MAT)
    M = 3e4
    ex = elastica.pure_couple(b, [M])
    errs = []
    for n in (32, 64):
        tip = cr.solve(cr.mesh(b, n), (0.0, 0.0, M), steps=4).steps[-1].tip
        errs.append(np.hypot(*(tip[:2] - ex.displacement[0])))
        assert tip[2] == pytest.approx(ex.rotation[0], rel=5e-3)
    assert errs[1] < 0.05 and errs[0] / errs[1] > 3.0


# ---------------------------------------------------------------- the fused solver at the size it is used (issue 21 item 13)

def _independent_forces(P, X, EI, EA, GA):
    """The internal force vector of a chain, written element by element from the module docstring's
    B-matrix form (f = Bᵀ(N, M1, M2), B = [r; e3 - z/l; e6 - z/l]) in plain Python floats: independent
    of the solver's complex-number, vectorised writing. P: (n+1, 3) current x, y, θ; X: reference."""
    n = len(X) - 1
    f = [0.0] * (3 * (n + 1))
    for k in range(n):
        l0 = math.hypot(X[k + 1][0] - X[k][0], X[k + 1][1] - X[k][1])
        b0 = math.atan2(X[k + 1][1] - X[k][1], X[k + 1][0] - X[k][0])
        dx, dy = P[k + 1][0] - P[k][0], P[k + 1][1] - P[k][1]
        l = math.hypot(dx, dy)
        c, s = dx / l, dy / l
        tm = 0.5 * (P[k][2] + P[k + 1][2])
        alpha = tm + math.remainder(math.atan2(dy, dx) - b0 - tm, 2 * math.pi)
        phi = 0.0 if math.isinf(GA[k]) else 12.0 * EI[k] / (GA[k] * l0 * l0)
        kb = EI[k] / (l0 * (1.0 + phi))
        t1, t2 = P[k][2] - alpha, P[k + 1][2] - alpha
        M1 = kb * ((4 + phi) * t1 + (2 - phi) * t2)
        M2 = kb * ((2 - phi) * t1 + (4 + phi) * t2)
        N = EA[k] * (l - l0) / l0
        r = (-c, -s, 0.0, c, s, 0.0)
        z = (s, -c, 0.0, -s, c, 0.0)
        for i in range(6):
            f[3 * k + i] += N * r[i] + M1 * ((i == 2) - z[i] / l) + M2 * ((i == 5) - z[i] / l)
    return np.array(f[3:])


def _independent_tip(m, wrench, steps=10):
    """The chain's equilibrium under the independent forces: Newton with a central-difference Jacobian
    (dense, numpy.linalg.solve: neither our tangent nor our banded solve) by load continuation from the
    last converged state, to a correction below 1e-13 µm: the tip (Δx, Δy, Δθ)."""
    X, n = m.X.tolist(), m.elements
    F = np.zeros(3 * n)
    F[-3:] = wrench

    def R(v):
        P = [[X[0][0], X[0][1], 0.0]] + [[X[k + 1][0] + v[3 * k], X[k + 1][1] + v[3 * k + 1], v[3 * k + 2]]
                                         for k in range(n)]
        return lam * F - _independent_forces(P, X, m.EI, m.EA, m.GA)

    u, h = np.zeros(3 * n), np.tile([1e-5, 1e-5, 1e-7], n)
    for lam in np.arange(1, steps + 1) / steps:
        for _ in range(40):
            J = np.empty((3 * n, 3 * n))
            for j in range(3 * n):
                e = np.zeros(3 * n)
                e[j] = h[j]
                J[:, j] = (R(u + e) - R(u - e)) / (2 * h[j])
            du = np.linalg.solve(J, -R(u))
            u = u + du
            if np.abs(du).max() <= 1e-13:
                break
        else:
            raise AssertionError("the reference did not converge")
    return u[-3:]


@pytest.mark.parametrize("wrench", [(0.0, 0.0, 1.0e5), (20.0, -50.0, 1.0e5), (-300.0, 150.0, -4.0e4)])
def test_16_element_tip_equals_an_independent_solution(wrench):
    """The seed's semicircular hinge meshed as the validation meshes every beam (16 elements), under a couple
    and two wrenches: the fused solver's tip equals the equilibrium of the independently written element
    law found by MINPACK, to 1e-9 µm (and 1e-11 rad)."""
    b = B.arc((0.0, 0.0), 100.0, -90.0, 180.0, 5.0, D, MAT)
    m = cr.mesh(b, 16)
    res = cr.solve(m, wrench, steps=10)
    assert res.converged
    ref = _independent_tip(m, wrench)
    tip = res.steps[-1].tip
    assert np.abs(tip[:2] - ref[:2]).max() <= 1e-9, (tip, ref)
    assert abs(tip[2] - ref[2]) <= 1e-11
    assert np.abs(tip[:2]).max() > 1.0  # a large deflection, not the linear range


def test_element_law_of_the_frame_matches_the_independent_forces():
    """`Elements.evaluate_pairs` (what memsyn_cli.validation.frame assembles) gives the same end forces as the
    independent writing, and `Elements.tangent` is their derivative (central differences), at a random
    large-rotation state of a sheared mesh, rotations past π included."""
    b = B.arc((0, 0), 100.0, -90, 200, 5.0, D, MAT)
    m = cr.mesh(b, 8, shear=True)
    rng = np.random.default_rng(7)
    U = np.r_[np.zeros((1, 3)), rng.normal(size=(8, 3)) * [4.0, 4.0, 2.5]]
    el = cr.Elements(m)
    P = m.X + U[:, :2]
    st = el.evaluate_pairs(P[:-1], P[1:], U[:-1, 2], U[1:, 2])
    f = np.zeros(3 * 9)
    for k in range(8):
        f[3 * k:3 * k + 6] += st.fe[k]
    ref = _independent_forces(np.c_[P, U[:, 2]].tolist(), m.X.tolist(), m.EI, m.EA, m.GA)
    assert np.abs(f[3:] - ref).max() <= 1e-9 * np.abs(ref).max()
    Ke, h = el.tangent(st), 1e-6
    for k in (0, 5):
        for j in range(6):
            d = np.zeros((8, 6))
            d[k, j] = h  # element k's end dofs (xa, ya, θa, xb, yb, θb) alone
            ends = lambda s: el.evaluate_pairs(P[:-1] + s * d[:, :2], P[1:] + s * d[:, 3:5], U[:-1, 2] + s * d[:, 2],  # noqa: E731
                                                U[1:, 2] + s * d[:, 5]).fe[k]
            fd = (ends(1) - ends(-1)) / (2 * h)
            assert np.abs(Ke[k][:, j] - fd).max() <= 1e-6 * np.abs(Ke[k]).max()


def test_past_the_euler_load_the_lu_fallback_finds_the_independent_equilibrium(monkeypatch):
    """A straight column pushed to 1.5× its Euler load (with a small side load) has an indefinite tangent on
    its way: Cholesky (pbsv) refuses it and the solver falls back to LU with pivoting (gbsv) on the general
    band; the equilibrium it reaches equals the independent writing's to 1e-12 µm."""
    calls = []
    general = cr._Model.band_general
    monkeypatch.setattr(cr._Model, "band_general", lambda self: calls.append(1) or general(self))
    L, EI = 100.0, 1.0e4
    m = cr.straight_mesh(L, 16, EI, 1e8)
    wrench = (-1.5 * math.pi**2 * EI / (4 * L**2), 1e-3, 0.0)
    res = cr.solve(m, wrench, steps=10)
    assert res.converged and calls
    assert np.abs(res.steps[-1].tip - _independent_tip(m, wrench)).max() <= 1e-12
