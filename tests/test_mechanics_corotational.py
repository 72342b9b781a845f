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
    b = B.arc((0, 0), 100.0, -90, 200, 5.0, D, MAT)
    model = cr._Model(cr.mesh(b, 12, shear=True))
    rng = np.random.default_rng(3)
    U = np.r_[np.zeros((1, 3)), rng.normal(size=(12, 3)) * [5.0, 5.0, 0.4]]
    _, _, _, ab = model.forces(U, True)
    n = model.ndof
    K = np.zeros((n, n))
    for j in range(n):
        for i in range(max(0, j - 5), min(n, j + 6)):
            K[i, j] = ab[10 + i - j, j]  # gbsv layout: 2 kl + ku + i - j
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
