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

import functools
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


@functools.lru_cache(maxsize=32)
def _band_index(n: int) -> np.ndarray:
    """Where each entry of the (n, 6, 6) element tangents of a clamped chain of n elements goes in
    gbsv's band layout with room for the fill-in, ab[2 kl + ku + i - j, j], kl = ku = 5, flattened;
    the entries of the clamped node go to one extra bin, dropped after the sum."""
    ndof = 3 * n
    gl = (3 * np.arange(n)[:, None] + np.arange(6)[None, :]) - 3  # free dof index per element dof
    ii, jj = np.meshgrid(np.arange(6), np.arange(6), indexing="ij")
    rows, cols = gl[:, ii], gl[:, jj]
    keep = ((rows >= 0) & (cols >= 0)).ravel()
    idx = np.where(keep, ((10 + rows - cols) * ndof + cols).ravel(), 16 * ndof)
    idx.flags.writeable = False
    return idx


class _Model:
    """A clamped chain's element law, residual and banded tangent, fused (built once per solve).

    At the sizes the validation uses (16 elements per beam) the solve is bound by the number of
    NumPy calls per Newton iteration, not by arithmetic. So the state, the load and the residual
    live in buffers of this object, every slice of them made once here, and the state is kept as
    the nodes' current positions and rotations P = (x, y, θ) (the chords are one subtraction).
    The element law is written in complex numbers: a chord dz = dx + i dy gives its length,
    direction e = dz/|dz| and rotation in one call each, and the end forces are f = (i q - N) e.
    With φ the chord's rotation relative to the mean of its nodes' rotations, θ̄1,2 = ∓Δθ/2 - φ,
    so M1,2 = ∓(k11 - k12) Δθ/2 - (k11 + k12) φ (one (2, E) product) and q = (M1 + M2)/l =
    -2 (k11 + k12) φ/l. The tangent's translational block is one complex product (see `band`), put
    into the band with the constant rotational block by one small matrix product and one bincount.
    """

    def __init__(self, m: Mesh):
        self.m = m
        n = m.elements
        self.el = el = Elements(m)
        self.ndof = 3 * n  # node 0 clamped
        self.X3 = np.zeros((n + 1, 3))
        self.X3[:, :2] = m.X
        self.kidx = _band_index(n)
        kd2 = 0.5 * (el.k11 - el.k12)
        self.kd2s, self.ikq = np.stack([-kd2, kd2]), -2j * el.ksum
        Lc = float(np.sum(el.l0))  # the length scale of the tolerances (moments as forces at Lc)
        self.scale, self.dscale = np.ones(3 * n), np.full(3 * n, 1.0 / Lc)
        self.scale[2::3], self.dscale[2::3] = 1.0 / Lc, 1.0
        self.P = P = self.X3.copy()
        self.R, self.F = np.empty(3 * n), np.zeros(3 * n)
        R3, F3 = self.R.reshape(n, 3), self.F.reshape(n, 3)
        self.views = (P[1:, :2], P[:-1, :2], P[:-1, 2], P[1:, 2], R3[:, :2], R3[:-1, :2], R3[:, 2], R3[:-1, 2],
                      F3[:, :2], F3[:, 2])
        self.d = np.empty((n, 2))
        self.dz = self.d.view(complex)[:, 0]  # the chords, as complex numbers (a view of d)
        self.Z = np.zeros((n, 4), complex)  # per element: A, w, κ e (see band) and k11 + i k12
        self.Z[:, 3] = el.k11 + 1j * el.k12
        self.Zf = self.Z.view(float)  # (n, 8): A, 0, Re w, Im w, κ c, κ s, k11, k12
        self.pos = np.full(n + 1, m.X[0, 0] + 1j * m.X[0, 1])  # the predictor's nodes (node 0 fixed)

    def chords(self, P: np.ndarray) -> np.ndarray:
        """The chords of the elements at state P, as complex numbers."""
        return (P[1:, :2] - P[:-1, :2]).view(complex)[:, 0]

    def _scatter(self, Ke: np.ndarray) -> np.ndarray:
        return np.bincount(self.kidx, Ke.ravel(), minlength=16 * self.ndof + 1)[:-1].reshape(16, self.ndof)

    def sections(self) -> None:
        """The element state at self.P: chord lengths l, directions e, N, (M1, M2) and φ."""
        el, dz = self.el, self.dz
        pb, pa, ta, tb = self.views[:4]
        np.subtract(pb, pa, out=self.d)
        self.l = l = np.abs(dz)
        self.e = dz / l
        # φ = β - β0 - (θa + θb)/2 on (-π, π]: the chord angle on the branch nearest the mean nodal
        # rotation, so that a rotation of any size is unambiguous without history
        w = dz * el.e0c * np.exp((ta + tb) * -0.5j)
        self.phi = phi = np.arctan2(w.imag, w.real)
        self.M = M = self.kd2s * (tb - ta)
        M -= el.ksum * phi
        self.N = el.ka * (l - el.l0)

    def residual(self) -> None:
        """self.R = self.F - f_int(self.P) over the free dofs; keeps the element state for `band`."""
        self.sections()
        Rf, Rf0, Rm, Rm0, Ff, Fm = self.views[4:]
        M = self.M
        g = self.ikq * self.phi / self.l - self.N  # i q - N
        self.q = g.imag
        fv = (g * self.e).view(float).reshape(-1, 2)  # end forces at the start node, global axes
        np.add(Ff, fv, out=Rf)  # node k + 1 ends element k (end force -f_k) ...
        Rf0 -= fv[1:]  # ... and starts element k + 1
        np.subtract(Fm, M[1], out=Rm)
        Rm0 -= M[0, 1:]

    def band(self) -> np.ndarray:
        """The consistent tangent at the last `residual`, banded for gbsv (16 rows).

        Its translational block T = ka e eᵀ + β p pᵀ - (q/l)(e pᵀ + p eᵀ) (Elements.tangent) is, with
        e² = cos 2β + i sin 2β, A = (ka + β)/2 and w = ((ka - β)/2 + i q/l) e²:
        T_xx = A + Re w, T_yy = A - Re w, T_xy = Im w; the rotation couplings are ±κ p."""
        el, l, e, Z = self.el, self.l, self.e, self.Z
        kap = el.ksum / l
        A = el.ka_half + (kap + 0.5 * self.N) / l
        Z[:, 0] = A
        np.multiply((el.ka - A) + 1j * (self.q / l), e * e, out=Z[:, 1])
        np.multiply(kap, e, out=Z[:, 2])
        return self._scatter(self.Zf @ _KE_CHAIN)

    def forces(self, U: np.ndarray, tangent: bool):
        """Internal force vector (free dofs), N, (M1, M2) and, if asked, the banded tangent at nodal
        displacements U (n+1, 3)."""
        np.add(self.X3, U, out=self.P)
        self.F[:] = 0.0
        self.residual()
        return -self.R, self.N, (self.M[0], self.M[1]), self.band() if tangent else None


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
# (6, 36): the same from the complex columns (A, w, κ e) seen as floats (A, 0, Re w, Im w, κ c, κ s):
# T_xx = A + Re w, T_xy = Im w, T_yy = A - Re w, v_x = κ s, v_y = -κ c
_KE_LINEAR = np.array([[1, 0, 1, 0, 0], [0, 0, 0, 0, 0], [1, 0, -1, 0, 0], [0, 1, 0, 0, 0], [0, 0, 0, 0, -1],
                       [0, 0, 0, 1, 0]], float) @ _KE_PATTERN[:5]
_KE_CHAIN = np.r_[_KE_LINEAR, _KE_PATTERN[5:]]  # (8, 36): and the rotational block from (k11, k12)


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
        self.e0c = (d0[:, 0] - 1j * d0[:, 1]) / self.l0  # conj of the reference chord's direction
        phi = 12.0 * m.EI / (m.GA * self.l0**2)
        k = m.EI / (self.l0 * (1.0 + phi))
        self.k11, self.k12 = k * (4 + phi), k * (2 - phi)
        self.ksum = self.k11 + self.k12
        self.kconst = self.k11[:, None] * _KE_PATTERN[5] + self.k12[:, None] * _KE_PATTERN[6]  # (E, 36) rotational
        self.ka = m.EA / self.l0
        self.ka_half = 0.5 * self.ka
        self.EA, self.EI = m.EA, m.EI

    def evaluate(self, X, U) -> "ElementState":
        """Chain connectivity: element e from node e to node e+1."""
        return self.evaluate_pairs(X[:-1] + U[:-1, :2], X[1:] + U[1:, :2], U[:-1, 2], U[1:, 2])

    def evaluate_pairs(self, xa, xb, ta, tb) -> "ElementState":
        """Current end positions xa, xb (E, 2) and nodal rotations ta, tb (E,) of every element:
        end forces fe (E, 6) and section forces; `tangent(state)` gives the stiffnesses."""
        dz = np.ascontiguousarray(xb - xa, dtype=float).view(complex)[:, 0]
        l = np.abs(dz)
        e = dz / l
        # Chord angle on the branch nearest to the element's mean nodal rotation: local rotations
        # stay small, so this picks the physical 2π multiple without history (a wrapped θ̄ alone
        # would let Newton land on a node turned by an extra 2π).
        tm = 0.5 * (ta + tb)
        alpha = tm + np.angle(dz * self.e0c * np.exp(-1j * tm))  # rigid rotation β - β0
        N = self.ka * (l - self.l0)
        t1, t2 = ta - alpha, tb - alpha
        M1 = self.k11 * t1 + self.k12 * t2
        M2 = self.k12 * t1 + self.k11 * t2
        q = (M1 + M2) / l
        f = ((1j * q - N) * e).view(float).reshape(-1, 2)  # (-N c - q s, -N s + q c)
        fe = np.empty((len(l), 6))
        fe[:, :2] = f
        fe[:, 3:5] = -f
        fe[:, 2] = M1
        fe[:, 5] = M2
        return ElementState(fe, N, M1, M2, e.real, e.imag, l, q)

    def tangent(self, st: "ElementState") -> np.ndarray:
        """Consistent element tangents Ke (E, 6, 6) at a state."""
        # K = Bᵀ K_l B + (z zᵀ/l) N + (r zᵀ + z rᵀ)(M1 + M2)/l², written out: with e = (c, s),
        # p = (s, -c), the translational dofs (0, 1, 3, 4) carry ±T, T = ka e eᵀ + β p pᵀ - (q/l)(e pᵀ + p eᵀ),
        # β = 2(k11 + k12)/l² + N/l; the rotations couple through ∓κ p, κ = (k11 + k12)/l; the
        # rotational block is [[k11, k12], [k12, k11]]. In complex numbers (_Model.band) one
        # (E, 6) @ (6, 36) product builds them all.
        l = st.l
        e = st.c + 1j * st.s
        kap = self.ksum / l
        A = 0.5 * (self.ka + (2.0 * kap + st.N) / l)
        Z = np.empty((len(l), 3), complex)
        Z[:, 0] = A
        Z[:, 1] = ((self.ka - A) + 1j * (st.q / l)) * (e * e)
        Z[:, 2] = kap * e
        return (Z.view(float) @ _KE_LINEAR + self.kconst).reshape(-1, 6, 6)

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
    or a Newton correction below 1e-10·L (the residual's round-off floor is reached).
    """
    from scipy.linalg import lapack

    model = _Model(m)
    F = np.zeros(model.ndof)
    F[-3:] = wrench
    ref = float(np.linalg.norm(F * model.scale))
    lam_list = np.arange(1, steps + 1) / steps if factors is None else np.asarray(factors, float)
    P = model.X3.copy()  # the nodes' positions and rotations
    out, ok, lam_done = [], True, 0.0
    prev = []  # the converged states before the last (up to two, (P, λ)): the predictor's
    gbsv = lapack.get_lapack_funcs("gbsv", dtype=np.float64)
    newton = lambda guess, lam: _newton(model, guess, lam * F, max(abs(lam) * ref, 1e-300), tol, max_iter, gbsv)  # noqa: E731
    with single_thread():
        for target in lam_list:
            dl, cuts = target - lam_done, 0
            while ok and lam_done < target:
                lam = target if lam_done + dl >= target - 1e-14 * abs(target) else lam_done + dl
                guess = _predict(model, [*prev, (P, lam_done)], lam) if prev else P
                Ptry, iters, res, conv = newton(guess, lam)
                if not conv and prev:  # the extrapolation overshot: start from the last state
                    Ptry, iters, res, conv = newton(P, lam)
                if conv:
                    prev = [*prev[-1:], (P, lam_done)]
                    P, lam_done = Ptry, lam
                else:
                    dl, cuts = dl / 2, cuts + 1
                    ok = cuts <= max_cuts
            if not ok:
                break
            out.append(Step(float(target), P - model.X3, model.N, model.M[0], model.M[1], iters, res))
    return Result(m, tuple(float(v) for v in wrench), tuple(out), ok)


def _predict(model: _Model, states: list, lam: float) -> np.ndarray:
    """The predictor in the elements' own variables: each chord's log (length and angle) and each
    node's rotation extrapolated to λ through the last two or three converged states (λ_i, P_i) by
    Lagrange's polynomial, the nodes rebuilt from the clamp along the chords. (Extrapolating the
    nodes' positions instead would shorten every chord that turns; the axial stiffness, orders above
    the bending's, would make that the predictor's residual, and Newton would need an iteration more
    per step. A couple turns every chord alike, linearly in λ: for it the predictor is exact.)"""
    (P, t2), ts = states[-1], [t for _, t in states[:-1]]
    w = [math.prod((lam - u) / (t - u) for u in (*ts, t2) if u != t) for t in ts]  # the basis at λ of each earlier state
    d2 = model.chords(P)
    logd, rot = 0.0, P[:, 2].copy()
    for wk, (Pk, _) in zip(w, states[:-1]):  # f(λ) = f2 + Σ w_k (f_k - f2), the weights summing to one
        logd = logd + wk * np.log(model.chords(Pk) / d2)
        rot += wk * (Pk[:, 2] - P[:, 2])
    out = np.empty_like(P)
    np.cumsum(d2 * np.exp(logd), out=model.pos[1:])
    model.pos[1:] += model.pos[0]
    out[:, :2] = model.pos.view(float).reshape(-1, 2)
    out[:, 2] = rot
    return out


def _newton(model: _Model, P0, Fext, ref, tol, max_iter, gbsv):
    """Newton at one load (ref: the norm of the scaled load) from state P0; returns (P, iterations,
    residual, converged), the model's N and M those at P when converged."""
    P, R, scale, dscale = model.P, model.R, model.scale, model.dscale
    P[:] = P0
    model.F[:] = Fext
    res = math.inf
    for it in range(1, max_iter + 1):
        model.residual()
        r = R * scale
        res = math.sqrt(r @ r) / ref
        if res <= tol:
            return P.copy(), it - 1, res, True
        # the band has gbsv's 2 kl + ku + 1 rows; R is rebuilt next iteration: solve in place
        _, _, x, info = gbsv(5, 5, model.band(), R, overwrite_ab=1, overwrite_b=1)
        step = float(np.abs(x * dscale).max())  # NaN or inf if the solve broke down
        if info != 0 or not math.isfinite(step):
            return P.copy(), it, res, False
        P[1:] += x.reshape(-1, 3)
        # Round-off floors the residual near eps·EA/ref. Newton converges quadratically, so once
        # a correction is below 1e-10 of the length scale (and 1e-10 rad), the error left after it
        # is of order its square (times the conditioning): converged, with N and M evaluated there.
        # The first correction counts too: from a predictor right to round-off (a couple turns
        # every chord alike, and the predictor in the chords' log is then exact) it is ~1e-16.
        if step <= 1e-10:
            model.sections()
            return P.copy(), it, res, True
    return P.copy(), max_iter, res, False
