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
The banded tangent (half-bandwidth 5) is solved by LAPACK's band Cholesky (pbsv), or LU (gbsv)
where it is indefinite, with BLAS pinned to one thread.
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
    NumPy calls per Newton iteration, not by arithmetic. So every array of an iteration is a buffer
    of this object, written in place (`out=`) through views made once here: the state P = (x, y, θ)
    of the nodes, its positions seen as complex numbers z = x + i y, the load, the residual, the
    element quantities and the band. The element law is written in complex numbers: a chord
    dz = z_b - z_a gives its length, direction e = dz/|dz| and rotation in one call each, and the end
    forces are f = (i q - N) e. With φ the chord's rotation relative to the mean of its nodes'
    rotations, θ̄1,2 = ∓Δθ/2 - φ, so M1,2 = m ∓ a with m = -(k11 + k12) φ, a = (k11 - k12) Δθ/2, and
    q = (M1 + M2)/l = 2m/l. Per element, Q = (f, a, m) gives the nodes' internal forces by one product
    (`_RESIDUAL`), as Z = (A, w, κ e, k11, k12) gives the tangent's band (`_KE_UPPER`), each through a
    window over the rows of elements K and K + 1 (node K + 1 ends the one and starts the other).
    The tangent is symmetric (dead loads, consistent tangent) and, along the load path of a hinge,
    positive definite: it is solved by Cholesky on LAPACK's upper band (pbsv), and by LU with pivoting
    on the general band (gbsv) where Cholesky finds it indefinite (a buckled or near-buckled chain).
    """

    def __init__(self, m: Mesh):
        self.m = m
        n = m.elements
        self.el = el = Elements(m)
        self.ndof = 3 * n  # node 0 clamped
        self.X3 = np.zeros((n + 1, 3))
        self.X3[:, :2] = m.X
        self.kd2, self.e0 = 0.5 * (el.k11 - el.k12), el.e0c.conjugate()
        self.K2 = np.empty(2 * n)  # u's parts to g's (see sections)
        np.negative(el.ka, out=self.K2[0::2])
        np.multiply(el.ksum, -2.0, out=self.K2[1::2])
        Lc = float(el.l0.sum())  # the length scale of the tolerances (moments as forces at Lc)
        self.scale, self.dscale = np.ones(3 * n), np.full(3 * n, 1.0 / Lc)
        self.scale[2::3], self.dscale[2::3] = 1.0 / Lc, 1.0
        self.P = P = self.X3.copy()
        z = P[:, :2].view(complex)[:, 0]  # the nodes as complex numbers (a strided view of P)
        self.state = (z[1:], z[:-1], P[:-1, 2], P[1:, 2], P[1:], P[:, 2], z[0])
        self.R, self.F, self.tmp = np.empty(3 * n), np.zeros(3 * n), np.empty(3 * n)
        self.R3 = self.R.reshape(n, 3)
        C = np.zeros((9, n), complex)
        self.dz, self.hm, self.ex, self.w, self.e, self.u, self.g, self.c, self.e2 = C
        self.tm_neg = self.hm.imag  # -(θa + θb)/2, the imaginary part of hm (its real part stays 0)
        self.l, self.dth, self.kap, self.b = np.empty((4, n))
        self.phi, self.q, self.uf, self.gf = self.u.imag, self.g.imag, self.u.view(float), self.g.view(float)
        # per element (f_x, f_y, a, m) and (b, ka/2, w, κ e, k11, k12) (A = b + ka/2: see band), and a
        # zero row each: the windows Qw, Zw see the rows of elements K and K + 1 side by side
        self.Q, self.Zf = np.zeros((n + 1, 4)), np.zeros((n + 1, 8))
        self.Qw = np.ndarray((n, 8), float, self.Q, strides=(32, 8))
        self.Zw = np.ndarray((n, 16), float, self.Zf, strides=(64, 8))
        self.fv, self.a, self.mq = self.Q[:n, :2].view(complex)[:, 0], self.Q[:n, 2], self.Q[:n, 3]
        self.Zf[:n, 1], self.Zf[:n, 6], self.Zf[:n, 7] = el.ka_half, el.k11, el.k12
        Z = self.Zf.view(complex)
        self.zcols = (self.Zf[:n, 0], Z[:n, 1], Z[:n, 2], self.c.real, self.c.imag)
        self.T = np.empty((n, 18))  # the upper band, row K = node K + 1's three columns (6 rows each)
        self.ab = self.T.reshape(3 * n, 6).T  # LAPACK's (6, 3n) upper band storage, Fortran order
        # the predictor's history: up to three converged states as rows (log l, β - β0 per chord,
        # interleaved, then θ per node), with their load factors and slots in the order converged
        self.H = np.zeros((3, 3 * n + 1))
        self.H[0, 0:2 * n:2] = np.log(el.l0)
        self.history = [(0, 0.0)]
        self.wv, self.v = np.zeros(3), np.empty(3 * n + 1)
        self.v_parts = (self.v[:2 * n].view(complex), self.v[2 * n:])

    @property
    def N(self) -> np.ndarray:
        """The axial forces at the last `sections`."""
        return -self.g.real

    @property
    def M(self) -> np.ndarray:
        """(M1, M2), the end moments at the last `sections`, (2, n)."""
        M = np.empty((2, len(self.a)))
        np.subtract(self.mq, self.a, out=M[0])
        np.add(self.mq, self.a, out=M[1])
        return M

    def sections(self) -> None:
        """The element state at self.P: chord lengths l, u = (l - l0) + i φ, g = -N - 2 i (k11 + k12) φ
        (i q l: divided by l in `residual`) and Q's a and m."""
        el, dz, tm_neg, ex, w = self.el, self.dz, self.tm_neg, self.ex, self.w
        zb, za, ta, tb = self.state[:4]
        np.subtract(zb, za, out=dz)
        # φ = β - β0 - (θa + θb)/2 on (-π, π]: the chord angle on the branch nearest the mean nodal
        # rotation, so that a rotation of any size is unambiguous without history
        np.add(ta, tb, out=tm_neg)
        np.multiply(tm_neg, -0.5, out=tm_neg)
        np.exp(self.hm, out=ex)
        np.multiply(dz, el.e0c, out=w)
        np.multiply(w, ex, out=w)
        np.arctan2(w.imag, w.real, out=self.phi)
        np.abs(dz, out=self.l)
        np.subtract(self.l, el.l0, out=self.u.real)
        np.multiply(self.uf, self.K2, out=self.gf)  # -ka (l - l0), -2 (k11 + k12) φ
        np.subtract(tb, ta, out=self.dth)
        np.multiply(self.kd2, self.dth, out=self.a)
        np.multiply(self.q, 0.5, out=self.mq)

    def residual(self) -> None:
        """self.R = self.F - f_int(self.P) over the free dofs; keeps the element state for `band`."""
        self.sections()
        np.divide(self.q, self.l, out=self.q)  # g = i q - N
        np.divide(self.dz, self.l, out=self.e)
        np.multiply(self.g, self.e, out=self.fv)  # end forces at the start node, global axes
        np.dot(self.Qw, _RESIDUAL, out=self.R3)
        np.subtract(self.F, self.R, out=self.R)

    def norm(self) -> float:
        """The residual's norm, moments measured as forces at the length scale."""
        np.multiply(self.R, self.scale, out=self.tmp)
        return math.sqrt(np.dot(self.tmp, self.tmp))

    def _element_tangents(self) -> None:
        """Z's columns b (A = b + ka/2), w, κ e at the last `residual`.

        The translational block T = ka e eᵀ + β p pᵀ - (q/l)(e pᵀ + p eᵀ) (Elements.tangent) is, with
        e² = cos 2β + i sin 2β, A = (ka + β)/2 and w = ((ka - A) + i q/l) e²:
        T_xx = A + Re w, T_yy = A - Re w, T_xy = Im w; the rotation couplings are ±κ p."""
        el, l, e, kap, b = self.el, self.l, self.e, self.kap, self.b
        bz, w, ke, cr, ci = self.zcols
        np.divide(el.ksum, l, out=kap)
        np.multiply(self.g.real, -0.5, out=b)
        np.add(kap, b, out=b)
        np.divide(b, l, out=bz)  # β/2 = (κ + N/2)/l
        np.subtract(el.ka_half, bz, out=cr)
        np.divide(self.q, l, out=ci)
        np.multiply(e, e, out=self.e2)
        np.multiply(self.c, self.e2, out=w)
        np.multiply(kap, e, out=ke)

    def band(self) -> np.ndarray:
        """The consistent tangent at the last `residual` in LAPACK's upper band storage (pbsv's, kd = 5),
        (6, 3n) Fortran order: one product of the window (elements K, K + 1) of Z with _KE_UPPER."""
        self._element_tangents()
        np.dot(self.Zw, _KE_UPPER, out=self.T)
        return self.ab

    def band_general(self) -> np.ndarray:
        """The same tangent in gbsv's general band layout (16 rows, room for the fill-in)."""
        n = self.m.elements
        Ke = self.Zf[:n] @ _KE_MODEL
        return np.bincount(_band_index(n), Ke.ravel(), minlength=16 * self.ndof + 1)[:-1].reshape(16, self.ndof)

    def forces(self, U: np.ndarray, tangent: bool):
        """Internal force vector (free dofs), N, (M1, M2) and, if asked, the banded tangents (upper,
        general) at nodal displacements U (n+1, 3)."""
        np.add(self.X3, U, out=self.P)
        self.F[:] = 0.0
        self.residual()
        bands = (self.band().copy(), self.band_general()) if tangent else None
        M1, M2 = self.M
        return -self.R, self.N, (M1, M2), bands

    def remember(self, lam: float) -> None:
        """Keep the converged state at self.P (its sections current) for the predictor."""
        n = self.m.elements
        slot = len(self.history) if len(self.history) < 3 else self.history.pop(0)[0]
        row = self.H[slot]
        np.log(self.l, out=row[0:2 * n:2])
        np.subtract(self.phi, self.tm_neg, out=row[1:2 * n:2])  # β - β0 = φ + (θa + θb)/2
        row[2 * n:] = self.P[:, 2]
        self.history.append((slot, lam))

    def predict(self, lam: float) -> None:
        """self.P = the predictor at λ, in the elements' own variables: each chord's log (length and
        angle) and each node's rotation extrapolated through the last two or three converged states
        (λ_i, P_i) by Lagrange's polynomial, the nodes rebuilt from the clamp along the chords.
        (Extrapolating the nodes' positions instead would shorten every chord that turns; the axial
        stiffness, orders above the bending's, would make that the predictor's residual, and Newton
        would need an iteration more per step. A couple turns every chord alike, linearly in λ: for
        it the predictor is exact.)"""
        ts = [t for _, t in self.history]
        self.wv[:] = 0.0
        for slot, t in self.history:  # the Lagrange basis at λ of each state
            self.wv[slot] = math.prod((lam - u) / (t - u) for u in ts if u != t)
        np.dot(self.wv, self.H, out=self.v)
        (logd, rot), zb, th = self.v_parts, self.state[0], self.state[5]
        np.exp(logd, out=self.dz)
        np.multiply(self.dz, self.e0, out=self.dz)
        self.dz[0] += self.state[6]  # from the clamped node
        np.add.accumulate(self.dz, out=zb)
        th[:] = rot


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
_KE_MODEL = _KE_CHAIN.copy()  # _Model's Zf: A = b + ka/2 from two columns
_KE_MODEL[1] = _KE_MODEL[0]


def _upper_pattern() -> np.ndarray:
    """(16, 18): the upper band's three columns of free node K (Fortran order: the node's column c,
    then the row r = kd + i - j, kd = 5) from Zf of elements K (its end b's block and its coupling
    to node K, its end a) and K + 1 (its end a's block), the window `_Model.Zw`. The three entries
    of each node's columns that reach two nodes back stay zero; those of the first node reaching
    the clamp are outside the matrix, where LAPACK does not read."""
    Ke = _KE_MODEL.reshape(8, 6, 6)
    W = np.zeros((2, 8, 3, 6))
    for c in range(3):
        for cp in range(3):
            if cp <= c:
                W[0, :, c, 5 + cp - c] = Ke[:, 3 + cp, 3 + c]
                W[1, :, c, 5 + cp - c] = Ke[:, cp, c]
            W[0, :, c, 2 + cp - c] = Ke[:, cp, 3 + c]
    return W.reshape(16, 18)


_KE_UPPER = _upper_pattern()


def _residual_pattern() -> np.ndarray:
    """(8, 3): a node's internal forces (x, y, θ) from Q = (f_x, f_y, a, m) of the element it ends (K)
    and of the one it starts (K + 1): -f_K + f_K+1 and M2_K + M1_K+1 = (m + a)_K + (m - a)_K+1."""
    W = np.zeros((2, 4, 3))
    W[0, 0, 0] = W[0, 1, 1] = -1.0
    W[1, 0, 0] = W[1, 1, 1] = 1.0
    W[0, 2, 2] = W[0, 3, 2] = W[1, 3, 2] = 1.0
    W[1, 2, 2] = -1.0
    return W.reshape(8, 3)


_RESIDUAL = _residual_pattern()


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
        self.ka = m.EA / self.l0
        self.ka_half = 0.5 * self.ka
        self.EA, self.EI = m.EA, m.EI

    @functools.cached_property
    def kconst(self) -> np.ndarray:
        """(E, 36): the tangents' constant rotational block [[k11, k12], [k12, k11]] (built on first use)."""
        return self.k11[:, None] * _KE_PATTERN[5] + self.k12[:, None] * _KE_PATTERN[6]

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
    ref = math.sqrt(np.dot(F * model.scale, F * model.scale))
    lam_list = np.arange(1, steps + 1) / steps if factors is None else np.asarray(factors, float)
    P = model.X3.copy()  # the last converged state: the nodes' positions and rotations
    out, ok, lam_done = [], True, 0.0
    solvers = lapack.get_lapack_funcs(("pbsv", "gbsv"), dtype=np.float64)

    def newton(lam, start):
        if start is not None:
            model.P[:] = start
        np.multiply(F, lam, out=model.F)
        return _newton(model, max(abs(lam) * ref, 1e-300), tol, max_iter, solvers)

    with single_thread():
        for target in lam_list:
            dl, cuts = target - lam_done, 0
            while ok and lam_done < target:
                lam = target if lam_done + dl >= target - 1e-14 * abs(target) else lam_done + dl
                extrapolated = len(model.history) > 1
                if extrapolated:
                    model.predict(lam)
                iters, res, conv = newton(lam, None if extrapolated else P)
                if not conv and extrapolated:  # the extrapolation overshot: start from the last state
                    iters, res, conv = newton(lam, P)
                if conv:
                    model.remember(lam)
                    P, lam_done = model.P.copy(), lam
                else:
                    dl, cuts = dl / 2, cuts + 1
                    ok = cuts <= max_cuts
            if not ok:
                break
            M1, M2 = model.M
            out.append(Step(float(target), P - model.X3, model.N, M1, M2, iters, res))
    return Result(m, tuple(float(v) for v in wrench), tuple(out), ok)


def _newton(model: _Model, ref, tol, max_iter, solvers):
    """Newton at the model's load (ref: the norm of the scaled load) from its state P; returns
    (iterations, residual, converged), the model's P, N and M those at the last iterate, its sections
    current there when converged."""
    pbsv, gbsv = solvers
    R, R3, tmp, dscale, P1 = model.R, model.R3, model.tmp, model.dscale, model.state[4]
    big = 1e-20 * len(R)  # ‖x‖² above it: some |x_i| > 1e-10
    res = math.inf
    for it in range(1, max_iter + 1):
        model.residual()
        res = model.norm() / ref
        if res <= tol:
            return it - 1, res, True
        # R is rebuilt next iteration: solve in place
        _, x, info = pbsv(model.band(), R, overwrite_ab=1, overwrite_b=1)
        if info > 0:  # not positive definite (R is untouched then): LU with pivoting
            _, _, x, info = gbsv(5, 5, model.band_general(), R, overwrite_ab=1, overwrite_b=1)
        np.multiply(x, dscale, out=tmp)
        step2 = float(np.dot(tmp, tmp))  # NaN or inf if the solve broke down
        if info != 0 or not math.isfinite(step2):
            return it, res, False
        np.add(P1, R3 if x is R else x.reshape(-1, 3), out=P1)
        # Round-off floors the residual near eps·EA/ref. Newton converges quadratically, so once
        # a correction is below 1e-10 of the length scale (and 1e-10 rad), the error left after it
        # is of order its square (times the conditioning): converged, with N and M evaluated there.
        # The first correction counts too: from a predictor right to round-off (a couple turns
        # every chord alike, and the predictor in the chords' log is then exact) it is ~1e-16.
        if step2 <= 1e-20 or (step2 <= big and np.abs(tmp).max() <= 1e-10):  # max |x_i| <= 1e-10
            model.sections()
            return it, res, True
    return max_iter, res, False
