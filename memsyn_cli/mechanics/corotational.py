"""Geometrically nonlinear co-rotational beam FE (planar), Newton's method with load stepping.

Each straight element (nodes 1, 2; initial length l0 and angle β0) carries a rigid frame
turning with its chord (current length l, angle β). In that frame it deforms little:

    u_l = l - l0 = (l² - l0²)/(l + l0)        θ̄_i = θ_i - (β - β0),  i = 1, 2
    N = EA u_l / l0                            [M1, M2] = EI/(l0(1+φ)) [[4+φ, 2-φ], [2-φ, 4+φ]] [θ̄1, θ̄2]

(φ = 12 EI χ/(GA l0²) adds shear flexibility, Timoshenko's static condensation; φ = 0 is
Euler–Bernoulli). With c = cos β, s = sin β, r = (-c, -s, 0, c, s, 0), z = (s, -c, 0, -s, c, 0),
the local strains vary as δ(u_l, θ̄1, θ̄2) = B δd with B = [r; e3 - z/l; e6 - z/l], so the
global internal force is f = Bᵀ (N, M1, M2) and the consistent tangent is

    K = Bᵀ K_l B + (z zᵀ/l) N + (r zᵀ + z rᵀ)(M1 + M2)/l²

(Crisfield, Non-linear FE Analysis of Solids and Structures, vol. 1, §7.3; Battini 2002).
The chord angle β is taken on the 2π branch nearest β0 + (θ1 + θ2)/2, so rotations of any
size (the roll-up's 2π) are exact and unambiguous. Node 0 is clamped; the end wrench (F_x, F_y, M) is a dead load at the last node.
The banded tangent (half-bandwidth 5) is solved by LAPACK gbsv with BLAS pinned to one thread.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from memsyn_cli.mechanics.beam import Beam
from memsyn_cli.mechanics.centreline import gauss


@dataclass(frozen=True)
class Mesh:
    X: np.ndarray  # (n+1, 2) node coordinates, µm
    EI: np.ndarray  # (n,) µN·µm²
    EA: np.ndarray  # (n,) µN
    GA: np.ndarray  # (n,) µN, shear rigidity divided by the shear factor (GA/χ); inf: no shear term
    width: np.ndarray  # (n,) µm, for strains
    depth_um: float = 1.0  # for stresses

    @property
    def elements(self) -> int:
        return len(self.EI)


def mesh(beam: Beam, elements: int = 64, shear: bool = False, shear_factor: float = 1.2) -> Mesh:
    """Straight elements between nodes on the centreline (split at its corners).

    Element rigidities are harmonic means over the element (3-point Gauss in s of 1/EI etc.),
    with E and G taken along the true tangent, the crystal direction of the material there.
    """
    path, prof = beam.path, beam.profile
    if path is None or prof is None:
        raise ValueError("mesh() needs a beam built from a centreline (beam.build/arc/straight/...)")
    L = path.length_um
    br = np.unique(path.breaks)
    pieces = np.diff(br)
    per = np.maximum(1, np.rint(elements * pieces / L)).astype(int)
    s = np.concatenate([np.linspace(a, b, k + 1)[:-1] for a, b, k in zip(br[:-1], br[1:], per)] + [[L]])
    X, _ = path.at(s)
    x, w = gauss(3)
    a, b = s[:-1, None], s[1:, None]
    sq = (a + b) / 2 + (b - a) / 2 * x
    _, th = path.at(sq.ravel())
    th = th.reshape(sq.shape)
    wd = prof(sq, L)
    E, G = beam.material.E_at(th), beam.material.G_at(th)
    d = beam.depth_um
    hm = lambda f: 2.0 / (w * (1.0 / f)).sum(1)  # noqa: E731  harmonic mean over the element
    GA = hm(G * d * wd) / shear_factor if shear else np.full(len(s) - 1, np.inf)
    return Mesh(X, hm(E * d * wd**3 / 12.0), hm(E * d * wd), GA, 2.0 / (w * (1.0 / wd)).sum(1), float(d))


def straight_mesh(length: float, elements: int, EI: float, EA: float, GA: float = math.inf, width: float = 1.0,
                  angle: float = 0.0) -> Mesh:
    """A uniform straight cantilever along `angle` from the origin (for the classical checks)."""
    t = np.linspace(0.0, length, elements + 1)
    X = np.c_[t * math.cos(angle), t * math.sin(angle)]
    f = lambda v: np.full(elements, float(v))  # noqa: E731
    return Mesh(X, f(EI), f(EA), f(GA), f(width))


@dataclass(frozen=True)
class Step:
    load_factor: float
    u: np.ndarray  # (n+1, 3) nodal (u_x, u_y, θ), µm and rad
    N: np.ndarray  # (n,) axial force, µN
    M1: np.ndarray  # (n,) local end moments, µN·µm
    M2: np.ndarray
    iterations: int
    residual: float  # relative residual norm at convergence

    @property
    def tip(self) -> np.ndarray:
        """(Δx, Δy, Δθ) of the loaded end."""
        return self.u[-1]


@dataclass(frozen=True)
class Result:
    mesh: Mesh
    wrench: tuple[float, float, float]
    steps: tuple[Step, ...]
    converged: bool

    def peak_strain(self, step: int = -1) -> float:
        """max over elements of |N|/EA + (w/2)·max(|M1|, |M2|)/EI."""
        st, m = self.steps[step], self.mesh
        return float(np.max(np.abs(st.N) / m.EA + m.width / 2 * np.maximum(np.abs(st.M1), np.abs(st.M2)) / m.EI))

    def peak_stress_MPa(self, step: int = -1) -> float:
        """max over elements of |N|/A + 6 max(|M1|, |M2|)/(d w²)."""
        st, m = self.steps[step], self.mesh
        d, w = m.depth_um, m.width
        return float(np.max(np.abs(st.N) / (d * w) + 6.0 * np.maximum(np.abs(st.M1), np.abs(st.M2)) / (d * w**2)))


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


class _Model:
    """Element kinematics and banded assembly for one mesh (built once per solve).

    The element loop is vectorised: each Newton iteration evaluates every element's force
    vector and tangent with a fixed, small number of array operations (no per-element Python).
    """

    def __init__(self, m: Mesh):
        self.m = m
        n = m.elements
        self.el = Elements(m)
        self.ndof = 3 * n  # node 0 clamped
        gl = (3 * np.arange(n)[:, None] + np.arange(6)[None, :]) - 3  # free dof index per element dof
        ii, jj = np.meshgrid(np.arange(6), np.arange(6), indexing="ij")
        rows, cols = gl[:, ii], gl[:, jj]
        keep = ((rows >= 0) & (cols >= 0)).ravel()
        # gbsv's band layout with room for the fill-in: ab[2 kl + ku + i - j, j], kl = ku = 5;
        # entries of the clamped node go to one extra bin, dropped after the sum
        self.kidx = np.where(keep, ((10 + rows - cols) * self.ndof + cols).ravel(), 16 * self.ndof)

    def forces(self, U: np.ndarray, tangent: bool):
        """Internal force vector (free dofs) and, if asked, the banded tangent (gbsv layout, 16 rows),
        at nodal state U (n+1, 3)."""
        st = self.el.evaluate(self.m.X, U)
        f = self.assemble_force(st)
        return f, st.N, (st.M1, st.M2), self.band(st) if tangent else None

    def assemble_force(self, st: "ElementState") -> np.ndarray:
        F = np.zeros((len(st.fe) + 1, 3))
        F[:-1] += st.fe[:, :3]
        F[1:] += st.fe[:, 3:]
        return F[1:].ravel()

    def band(self, st: "ElementState") -> np.ndarray:
        Ke = self.el.tangent(st)
        return np.bincount(self.kidx, Ke.ravel(), minlength=16 * self.ndof + 1)[:-1].reshape(16, self.ndof)


@dataclass(frozen=True)
class ElementState:
    fe: np.ndarray  # (E, 6) element end forces, global axes
    N: np.ndarray  # (E,) axial force
    M1: np.ndarray  # (E,) end moments
    M2: np.ndarray
    c: np.ndarray  # current chord direction and length
    s: np.ndarray
    l: np.ndarray
    q: np.ndarray  # (M1 + M2)/l, the shear force


def _ke_pattern() -> np.ndarray:
    """(7, 36): how T_xx, T_xy, T_yy, v_x, v_y, k11, k12 fill an element tangent (see Elements)."""
    P = np.zeros((7, 6, 6))
    t, sg, ax = (0, 1, 3, 4), (1, 1, -1, -1), (0, 1, 0, 1)
    tix = {(0, 0): 0, (0, 1): 1, (1, 0): 1, (1, 1): 2}
    for i, si, ai in zip(t, sg, ax):
        for j, sj, aj in zip(t, sg, ax):
            P[tix[ai, aj], i, j] = si * sj
        for rot in (2, 5):
            P[3 + ai, rot, i] = P[3 + ai, i, rot] = -si
    P[5, 2, 2] = P[5, 5, 5] = 1.0
    P[6, 2, 5] = P[6, 5, 2] = 1.0
    return P.reshape(7, 36)


_KE_PATTERN = _ke_pattern()


class Elements:
    """The co-rotational element law of a set of straight elements, vectorised over the elements.

    Element e joins nodes e and e+1 of a chain (`X` (n+1, 2) reference coordinates); callers with
    other connectivities pass the two end nodes of every element as separate chains of length 2
    through `evaluate_pairs`. Returns the element end forces fe (E, 6) = Bᵀ(N, M1, M2) and, if
    asked, the consistent tangents Ke (E, 6, 6) of the module docstring.
    """

    def __init__(self, m: Mesh, X0a=None, X0b=None):
        a = m.X[:-1] if X0a is None else X0a
        b = m.X[1:] if X0b is None else X0b
        d0 = b - a
        self.l0 = np.hypot(d0[:, 0], d0[:, 1])
        self.l0sq = self.l0**2
        self.b0 = np.arctan2(d0[:, 1], d0[:, 0])
        phi = 12.0 * m.EI / (m.GA * self.l0**2)
        k = m.EI / (self.l0 * (1.0 + phi))
        self.k11, self.k12 = k * (4 + phi), k * (2 - phi)
        self.ka = m.EA / self.l0
        self.EA, self.EI = m.EA, m.EI

    def evaluate(self, X, U) -> "ElementState":
        """Chain connectivity: element e from node e to node e+1."""
        return self.evaluate_pairs(X[:-1] + U[:-1, :2], X[1:] + U[1:, :2], U[:-1, 2], U[1:, 2])

    def evaluate_pairs(self, xa, xb, ta, tb) -> "ElementState":
        """Current end positions xa, xb (E, 2) and nodal rotations ta, tb (E,) of every element:
        end forces fe (E, 6) and section forces; `tangent(state)` gives the stiffnesses."""
        dx, dy = xb[:, 0] - xa[:, 0], xb[:, 1] - xa[:, 1]
        l = np.sqrt(dx * dx + dy * dy)
        c, s = dx / l, dy / l
        # Chord angle on the branch nearest to the element's mean nodal rotation: local rotations
        # stay small, so this picks the physical 2π multiple without history (a wrapped θ̄ alone
        # would let Newton land on a node turned by an extra 2π).
        tm = 0.5 * (ta + tb)
        alpha = tm + _wrap(np.arctan2(dy, dx) - self.b0 - tm)  # rigid rotation β - β0
        N = self.ka * (l * l - self.l0sq) / (l + self.l0)
        t1, t2 = ta - alpha, tb - alpha
        M1 = self.k11 * t1 + self.k12 * t2
        M2 = self.k12 * t1 + self.k11 * t2
        q = (M1 + M2) / l
        fe = np.empty((len(l), 6))
        fe[:, 0] = -N * c - q * s
        fe[:, 1] = -N * s + q * c
        fe[:, 2] = M1
        fe[:, 3] = -fe[:, 0]
        fe[:, 4] = -fe[:, 1]
        fe[:, 5] = M2
        return ElementState(fe, N, M1, M2, c, s, l, q)

    def tangent(self, st: "ElementState") -> np.ndarray:
        """Consistent element tangents Ke (E, 6, 6) at a state."""
        c, s, l, q, N = st.c, st.s, st.l, st.q, st.N
        # K = Bᵀ K_l B + (z zᵀ/l) N + (r zᵀ + z rᵀ)(M1 + M2)/l², written out: with e = (c, s),
        # p = (s, -c), the translational dofs (0, 1, 3, 4) carry ±T, T = ka e eᵀ + β p pᵀ - (q/l)(e pᵀ + p eᵀ),
        # β = 2(k11 + k12)/l² + N/l; the rotations couple through ∓κ p, κ = (k11 + k12)/l; the
        # rotational block is [[k11, k12], [k12, k11]]. One (E, 7) @ (7, 36) product builds them all.
        ql = q / l
        ksum = self.k11 + self.k12
        beta = 2.0 * ksum / (l * l) + N / l
        kap = ksum / l
        cc, ss, cs = c * c, s * s, c * s
        C = np.empty((len(l), 7))
        C[:, 0] = self.ka * cc + beta * ss - 2.0 * ql * cs
        C[:, 1] = (self.ka - beta) * cs - ql * (ss - cc)
        C[:, 2] = self.ka * ss + beta * cc + 2.0 * ql * cs
        C[:, 3] = kap * s
        C[:, 4] = -kap * c
        C[:, 5] = self.k11
        C[:, 6] = self.k12
        return (C @ _KE_PATTERN).reshape(-1, 6, 6)

    def energy(self, N, M1, M2):
        """Strain energy of every element: N²/(2 ka) + ½ θ̄ᵀ kb θ̄ (θ̄ from the end moments)."""
        det = self.k11**2 - self.k12**2
        t1 = (self.k11 * M1 - self.k12 * M2) / det
        t2 = (-self.k12 * M1 + self.k11 * M2) / det
        return 0.5 * N * N / self.ka + 0.5 * (M1 * t1 + M2 * t2)


_CONTROLLER = []  # one threadpoolctl controller per process: scanning the loaded libraries costs ~0.4 ms


def single_thread():
    """A context limiting BLAS/OpenMP to one thread (DESIGN.md §3): for these small dense or banded
    systems threading only adds overhead. The library scan is done once per process."""
    from threadpoolctl import ThreadpoolController

    if not _CONTROLLER:
        import scipy.linalg  # noqa: F401  load the BLAS libraries before the scan

        _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0].limit(limits=1)


def solve(m: Mesh, wrench, steps: int = 10, factors=None, tol: float = 1e-10, max_iter: int = 30,
          max_cuts: int = 8) -> Result:
    """Load the last node with λ·(F_x, F_y, M), λ over `factors` (default k/steps), Newton at each λ.

    A step whose Newton iteration does not converge is cut in half (up to max_cuts times).
    Convergence: ‖R‖ ≤ tol·‖λ F_ext‖ (moments measured as forces at the beam's length scale L),
    or a Newton correction below 1e-13·L (the residual's round-off floor is reached).
    """
    from scipy.linalg import lapack

    model = _Model(m)
    n = m.elements
    F = np.zeros(model.ndof)
    F[-3:] = wrench
    Lc = float(np.sum(model.el.l0))
    scale = np.tile([1.0, 1.0, 1.0 / Lc], n)
    dscale = np.tile([1.0 / Lc, 1.0 / Lc, 1.0], n)
    lam_list = np.arange(1, steps + 1) / steps if factors is None else np.asarray(factors, float)
    U = np.zeros((n + 1, 3))
    out, ok, lam_done = [], True, 0.0
    prev = None  # the converged state before the last one, (U, λ): a secant predictor for the next load
    gbsv = lapack.get_lapack_funcs("gbsv", dtype=np.float64)
    with single_thread():
        for target in lam_list:
            dl, cuts = target - lam_done, 0
            while ok and lam_done < target:
                lam = target if lam_done + dl >= target - 1e-14 * abs(target) else lam_done + dl
                guess = U if prev is None else U + (U - prev[0]) * ((lam - lam_done) / (lam_done - prev[1]))
                Utry, iters, res, conv, last = _newton(model, guess, lam * F, scale, dscale, tol, max_iter, gbsv)
                if not conv and prev is not None:  # the secant overshot: start from the last state
                    Utry, iters, res, conv, last = _newton(model, U, lam * F, scale, dscale, tol, max_iter, gbsv)
                if conv:
                    prev = (U, lam_done)
                    U, lam_done = Utry, lam
                else:
                    dl, cuts = dl / 2, cuts + 1
                    ok = cuts <= max_cuts
            if not ok:
                break
            N, M12 = last if last is not None else model.forces(U, False)[1:3]
            out.append(Step(float(target), U.copy(), N, M12[0], M12[1], iters, res))
    return Result(m, tuple(float(v) for v in wrench), tuple(out), ok)


def _newton(model: _Model, U0, Fext, scale, dscale, tol, max_iter, gbsv):
    """Newton at one load; returns (U, iterations, residual, converged, (N, (M1, M2)) or None)."""
    U = U0.copy()
    ref = max(float(np.linalg.norm(Fext * scale)), 1e-300)
    res = math.inf
    for it in range(1, max_iter + 1):
        st = model.el.evaluate(model.m.X, U)
        R = Fext - model.assemble_force(st)
        res = float(np.linalg.norm(R * scale)) / ref
        if res <= tol:
            return U, it - 1, res, True, (st.N, (st.M1, st.M2))
        _, _, x, info = gbsv(5, 5, model.band(st), R, overwrite_ab=1)  # the band has gbsv's 2 kl + ku + 1 rows
        if info != 0 or not np.all(np.isfinite(x)):
            return U, it, res, False, None
        U[1:] += x.reshape(-1, 3)
        # Round-off floors the residual near eps·EA/ref. Newton converges quadratically, so once
        # a correction is below 1e-10 of the length scale (and 1e-10 rad), the error left after it
        # is of order its square (times the conditioning): the iterate is converged without another evaluation.
        if it > 1 and float(np.max(np.abs(x * dscale))) <= 1e-10:
            return U, it, res, True, None
    return U, max_iter, res, False, None
