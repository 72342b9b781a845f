"""The whole-device beam model (memsyn_cli.validation.frame) against closed forms and conservation:
an end couple bends an arc into an arc (curvature change M/EI); a four-bar whose hinges are stiff
in everything but rotation follows the closed-form four-bar and the PRB springs' torque; the work
of the input torque equals the strain energy."""

import math

import numpy as np
import pytest

from memsyn_cli.kinematics.analysis import positions
from memsyn_cli.mechanics import corotational as cr
from memsyn_cli.validation import frame as fr

EI, EA = 2.0e5, 5.0e7  # µN·µm², µN


def arc_mesh(center, R, a0, sweep, n):
    t = a0 + np.linspace(0.0, sweep, n + 1)
    X = np.c_[center[0] + R * np.cos(t), center[1] + R * np.sin(t)]
    f = lambda v: np.full(n, float(v))  # noqa: E731
    return cr.Mesh(X, f(EI), f(EA), f(math.inf), f(3.0))


@pytest.mark.parametrize("n", [32, 64, 128])
def test_end_couple_keeps_an_arc(n):
    """Ground at the arc's start, one rigid body at its end turned by θ with its pivot free: a pure
    couple. Exact: every section's curvature changes by M/EI (a new arc, same length), M = EI θ / L."""
    R, sweep, theta = 100.0, math.pi, 0.6
    L = R * sweep
    m = arc_mesh((0.0, 0.0), R, -math.pi / 2, sweep, n)
    body = fr.Bodies(np.array([m.X[-1]]))
    dev = fr.Device(body, [fr.BeamLink("J", m, fr.GROUND, 0)], [fr.joint_rotation("J", fr.GROUND, 0)])
    st = None
    for k in range(1, 7):  # a few steps, as the validation marches
        st = dev.solve([theta * k / 6], np.zeros(dev.nq) if st is None else st.q,
                       np.zeros(1) if st is None else st.lam)
    M = EI * theta / L
    # constant moment along the beam; the chords are shorter than the arc by (1 - sin x / x), x = sweep/(2n)
    x = sweep / (2 * n)
    assert abs(st.lam[0] / M - 1) <= 1.05 * x * x / 6
    kappa = 1.0 / R + M / EI
    s = np.linspace(0.0, L, n + 1)
    t0 = 0.0  # tangent at the start (-90° on the circle): along +x
    exact = m.X[0] + np.c_[np.sin(t0 + kappa * s) - math.sin(t0), -np.cos(t0 + kappa * s) + math.cos(t0)] / kappa
    xy = dev.X + st.nodes[:, :2]
    err = float(np.max(np.hypot(*(xy - exact).T)))
    # chords of the straight elements: O(h²), so 1e-3 µm at 32 elements on a 314 µm beam
    assert err <= 0.4 * (L / n) ** 2 * kappa
    assert st.nodes[-1, 2] == pytest.approx(theta, abs=1e-12)
    assert np.allclose(st.N, 0.0, atol=1e-6 * M / R)  # no axial force in pure bending


def test_end_couple_converges_at_second_order():
    errs = []
    for n in (32, 64):
        R, sweep, theta = 100.0, math.pi, 0.6
        m = arc_mesh((0.0, 0.0), R, -math.pi / 2, sweep, n)
        dev = fr.Device(fr.Bodies(np.array([m.X[-1]])), [fr.BeamLink("J", m, fr.GROUND, 0)],
                        [fr.joint_rotation("J", fr.GROUND, 0)])
        st = dev.solve([theta], np.zeros(dev.nq), np.zeros(1))
        kappa = 1.0 / R + EI * theta / (R * sweep) / EI
        end = m.X[0] + np.array([math.sin(kappa * R * sweep), 1 - math.cos(kappa * R * sweep)]) / kappa
        errs.append(float(np.hypot(*(m.X[-1] + st.nodes[-1, :2] - end))))
    assert 3.5 <= errs[0] / errs[1] <= 4.5


# --------------------------------------------------------------------------- a four-bar of stiff short hinges

D, M = np.array([0.0, 0.0]), np.array([1000.0, 0.0])
A, B, C = 300.0, 900.0, 700.0  # input, coupler, output
K = 9.0e4  # hinge rotational stiffness, µN·µm/rad


def short_beam(J, direction, ell):
    """Two elements of length ell/2 across J: rotational stiffness EI/ell = K, stiff in translation
    (12 EI/ell³ and EA/ell ≥ 1e10 µN/µm against joint forces of ~100 µN). Bent by a couple it turns
    about a pole ell·θ/12 from its midpoint, so the device tends to the PRB linkage linearly in ell."""
    e = np.array([math.cos(direction), math.sin(direction)])
    X = np.array([J - e * ell / 2, J, J + e * ell / 2])
    return cr.Mesh(X, np.full(2, K * ell), np.full(2, 1e8), np.full(2, math.inf), np.full(2, 1e-3))


def stiff_fourbar(ell=0.01):
    phi0 = math.radians(70.0)
    L0, E0, _ = positions(A, B, C, 1000.0, np.array([phi0]), 1.0)
    L0, E0 = L0[0], E0[0]
    # bodies: input (ref D), coupler (ref L), output (ref E)
    bodies = fr.Bodies(np.array([D, L0, E0]))
    g, inp, cpl, out = fr.GROUND, 0, 1, 2
    beams = [fr.BeamLink("D", short_beam(D, 1.0, ell), g, inp), fr.BeamLink("L", short_beam(L0, 2.0, ell), inp, cpl),
             fr.BeamLink("E", short_beam(E0, 0.3, ell), cpl, out), fr.BeamLink("M", short_beam(M, -1.0, ell), out, g)]
    dev = fr.Device(bodies, beams, [fr.joint_rotation("D", g, inp)])
    return dev, phi0, L0, E0


def closed_form(phi0, L0, E0, dphi):
    """Angles and the PRB springs' torque Σ k θ_j dθ_j/dφ from the closed-form four-bar and its
    velocity ratios (ω3/ω2 = a sin(ψ − φ)/(b sin(θ3 − ψ)), ω4/ω2 = a sin(φ − θ3)/(c sin(ψ − θ3)))."""
    phi = phi0 + dphi
    L, E, _ = positions(A, B, C, 1000.0, phi, 1.0)
    th3 = np.arctan2(E[:, 1] - L[:, 1], E[:, 0] - L[:, 0])
    psi = np.arctan2(E[:, 1], E[:, 0] - 1000.0)
    th30, psi0 = math.atan2(*(E0 - L0)[::-1]), math.atan2(E0[1], E0[0] - 1000.0)
    w3 = A * np.sin(psi - phi) / (B * np.sin(th3 - psi))
    w4 = A * np.sin(phi - th3) / (C * np.sin(psi - th3))
    j = {"D": (dphi, 1.0), "L": ((th3 - th30) - dphi, w3 - 1.0), "E": ((psi - psi0) - (th3 - th30), w4 - w3),
         "M": (-(psi - psi0), -w4)}
    T = sum(K * th * dth for th, dth in j.values())
    return th3 - th30, psi - psi0, T


def rigid_guess(dev, phi0, L0, E0, dphi):
    """Newton's start: the bodies where the closed-form linkage puts them, the hinges' middle nodes
    at the joints (a hinge this stiff does not forgive a linear first step)."""
    L, E, _ = positions(A, B, C, 1000.0, np.array([phi0 + dphi]), 1.0)
    L, E = L[0], E[0]
    th3, psi, _ = closed_form(phi0, L0, E0, np.array([dphi]))
    q = np.zeros(dev.nq)
    q[0:3] = (0.0, 0.0, dphi)
    q[3:6] = (*(L - L0), th3[0])
    q[6:9] = (*(E - E0), psi[0])
    for k, (dj, t) in enumerate(((0.0 * L, dphi / 2), (L - L0, (dphi + th3[0]) / 2), (E - E0, (th3[0] + psi[0]) / 2),
                                 (0.0 * L, psi[0] / 2))):
        q[9 + 3 * k:12 + 3 * k] = (*dj, t)
    return q


def test_stiff_hinges_follow_the_closed_form_fourbar():
    """Output and coupler angles and the input torque against the closed form, for hinges of length
    ell and ell/2: the error halves (first order in ell), and the Richardson limit ell → 0 reproduces
    the PRB kinematics to 1e-6° and its springs' torque to 1e-6 (the round-off of 1000 µm coordinates
    keeps ell itself from going much smaller)."""
    dphi = np.radians(np.linspace(-30.0, 30.0, 9))
    res = {}
    for ell in (0.02, 0.01):
        dev, phi0, L0, E0 = stiff_fourbar(ell)
        th3, psi, T = closed_form(phi0, L0, E0, dphi)
        states = [dev.solve([d], rigid_guess(dev, phi0, L0, E0, d), np.zeros(1)) for d in dphi]
        assert all(st is not None for st in states)
        res[ell] = (np.array([st.q[5] for st in states]) - th3, np.array([st.q[8] for st in states]) - psi,
                    (np.array([st.lam[0] for st in states]) - T) / np.max(np.abs(T)))
    for k in range(3):
        e2, e1 = res[0.02][k], res[0.01][k]
        big = np.abs(e2) > 1e-3 * np.max(np.abs(e2))
        assert np.allclose(e2[big] / e1[big], 2.0, rtol=0.02)  # first order in ell
        limit = 2 * e1 - e2
        assert np.max(np.abs(limit)) <= (math.radians(1e-6) if k < 2 else 1e-6)
    assert np.degrees(np.max(np.abs(res[0.01][1]))) <= 1e-4  # and already close at ell = 0.01 µm


def test_the_prb_kinematics_derivative_is_the_velocity_ratio():
    """The PRB side (fr.Kinematics): pins and one driver; dq/du from the implicit function theorem
    equals the closed-form velocity ratios."""
    dev, phi0, L0, E0 = stiff_fourbar()
    pins = [fr.pin(j, a, b, xy, ax) for j, a, b, xy in (("D", -1, 0, D), ("L", 0, 1, L0), ("E", 1, 2, E0),
                                                       ("M", 2, -1, M)) for ax in (0, 1)]
    kin = fr.Kinematics(dev.bodies, pins)
    drv = [fr.joint_rotation("D", -1, 0)]
    q = kin.solve(drv, [0.4], np.zeros(9))
    th3, psi, _ = closed_form(phi0, L0, E0, np.array([0.4]))
    assert q[5] == pytest.approx(th3[0], abs=1e-12) and q[8] == pytest.approx(psi[0], abs=1e-12)
    dq = kin.jacobian(q, drv)[:, 0]
    phi = phi0 + 0.4
    L, E, _ = positions(A, B, C, 1000.0, np.array([phi]), 1.0)
    t3, ps = th3[0] + math.atan2(*(E0 - L0)[::-1]), psi[0] + math.atan2(E0[1], E0[0] - 1000.0)
    assert dq[5] == pytest.approx(A * math.sin(ps - phi) / (B * math.sin(t3 - ps)), rel=1e-10)
    assert dq[8] == pytest.approx(A * math.sin(phi - t3) / (C * math.sin(ps - t3)), rel=1e-10)


def test_tangent_of_the_device_is_consistent():
    """The Newton matrix (condensed in solve, whole in _system) against central differences of the residual."""
    m = arc_mesh((0.0, 0.0), 100.0, -math.pi / 2, math.pi, 12)
    dev = fr.Device(fr.Bodies(np.array([m.X[-1], [50.0, 80.0]])),
                    [fr.BeamLink("J", m, fr.GROUND, 0), fr.BeamLink("K", arc_mesh((60.0, 60.0), 40.0, 0.3, 2.0, 8), 0, 1)],
                    [fr.joint_rotation("J", fr.GROUND, 0), fr.point_along("F", 1, (50.0, 80.0), 0.4)])
    rng = np.random.default_rng(2)
    q = rng.normal(size=dev.nq)
    q[2::3] *= 0.1
    lam, u = np.array([300.0, -20.0]), np.array([0.1, 0.5])
    r0, A_, _, _ = dev._system(q, lam, u)
    A_ = A_.toarray()
    n, h = len(r0), 1e-6
    fd = np.empty((n, n))
    for j in range(n):
        x = np.r_[q, lam]
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        fd[:, j] = (dev._system(xp[:dev.nq], xp[dev.nq:], u)[0] - dev._system(xm[:dev.nq], xm[dev.nq:], u)[0]) / (2 * h)
    assert np.max(np.abs(A_ - fd)) <= 1e-6 * np.max(np.abs(fd))
    # the condensed Newton step solves the same system
    dq, dlam, _ = dev._newton_step(q, lam, u)
    full = np.linalg.solve(A_, -r0)
    assert np.allclose(np.r_[dq, dlam], full, rtol=1e-8, atol=1e-10 * np.max(np.abs(full)))
