"""The independent reference: plane-stress continuum finite elements of the drawn beams (scikit-fem,
the optional `fem` extra), quadratic triangles (ElementVector(ElementTriP2)).

A beam's mesh is mapped along it (`arc_mesh`: `across` elements over the width, `along` over the
length, each quad cut in two), so several elements always span the width. Its ends are joined to
rigid bodies by multipoint constraints (every node of an end face moves with the body:
u = u_b + (R(θ_b) − I)(X − X_b)); a clamped end is a body that does not move.

- `hinge_linear`: linear elasticity of one beam clamped at its start face, the other face rigid:
  the 3×3 compliance there, the rotational stiffness M/θ under a pure couple (the end free to
  translate, as k = 1/∫ds/EI of seed Eq. 1 assumes), and the centre of elastic weights (the point
  where a force turns the end face not at all).
- `Fourbar`: the whole four-bar with every beam a continuum, geometrically nonlinear (total
  Lagrangian, St Venant–Kirchhoff, plane stress), the links rigid bodies as in the beam model, the
  input turned by a pure torque (rotation control of the input body, its pivot free): the output
  angle and the torque to compare with memsyn_cli.validation.frame.

Units: µm, µN, MPa (= µN/µm²).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _skfem():
    try:
        import skfem  # noqa: F401
    except ImportError as exc:  # pragma: no cover - the optional extra
        raise ImportError("the continuum reference needs scikit-fem: pip install 'memsyn[fem]'") from exc
    import skfem

    return skfem


def plane_stress(E: float, nu: float) -> tuple[float, float]:
    """Lamé constants (λ*, μ) of plane stress."""
    return E * nu / (1 - nu * nu), E / (2 * (1 + nu))


def arc_mesh(center, R: float, w: float, a0: float, sweep: float, across: int = 4, along: int | None = None):
    """Mapped triangle mesh of the annular sector R ± w/2, angles a0 … a0 + sweep (rad)."""
    sk = _skfem()
    if along is None:
        along = max(8, int(math.ceil(abs(sweep) * R / w * across / 2)))
    r = np.linspace(R - w / 2, R + w / 2, across + 1)
    t = np.linspace(a0, a0 + sweep, along + 1)
    m = sk.MeshTri.init_tensor(t, r)  # x: angle, y: radius
    a, rr = m.p
    p = np.array([center[0] + rr * np.cos(a), center[1] + rr * np.sin(a)])
    tri = m.t
    # keep counter-clockwise triangles after the map
    x, y = p[:, tri]
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    tri = np.where(area < 0, tri[[0, 2, 1]], tri)
    return sk.MeshTri(p, tri), (t[0], t[-1])


@dataclass(frozen=True)
class Beam:
    """One beam's continuum: mesh, basis, stiffness, and the dofs of its two end faces."""

    basis: object
    K: object  # scipy sparse, linear stiffness (× depth)
    lam: float
    mu: float
    depth: float
    start_dofs: np.ndarray  # (k, 2) x/y dof indices of the nodes on the start face
    end_dofs: np.ndarray
    xy: np.ndarray  # (2, N) dof locations
    ndofs: int


def beam(center, R, w, a0, sweep, E, nu, depth, across=4, along=None) -> Beam:
    sk = _skfem()
    from skfem.models.elasticity import linear_elasticity

    mesh, (ta, tb) = arc_mesh(center, R, w, a0, sweep, across, along)
    basis = sk.Basis(mesh, sk.ElementVector(sk.ElementTriP2()))
    lam, mu = plane_stress(E, nu)
    K = sk.asm(linear_elasticity(lam, mu), basis) * depth
    ix, iy = basis.split_indices()
    loc = basis.doflocs[:, ix]
    ang = np.arctan2(loc[1] - center[1], loc[0] - center[0])
    tol = 1e-9 * max(1.0, abs(sweep))

    def on(t):
        d = np.remainder(ang - t + np.pi, 2 * np.pi) - np.pi
        k = np.abs(d) <= tol
        return np.c_[ix[k], iy[k]]

    return Beam(basis, K, lam, mu, depth, on(ta), on(tb), basis.doflocs, basis.N)


@dataclass(frozen=True)
class LinearHinge:
    stiffness_uNum_per_rad: float  # M/θ under a pure end couple
    elastic_center_um: tuple[float, float]
    compliance: np.ndarray  # 3×3 at the end face's midpoint: (u_x, u_y, θ) from (F_x, F_y, M)
    dofs: int


def _rigid_T(b: Beam, clamp: np.ndarray, rigid: np.ndarray, P):
    """u_full = T u_red: free dofs kept, `clamp` face fixed, `rigid` face moving with 3 dofs at P (linear)."""
    from scipy.sparse import coo_matrix

    keep = np.ones(b.ndofs, bool)
    keep[clamp.ravel()] = False
    keep[rigid.ravel()] = False
    free = np.nonzero(keep)[0]
    nf = len(free)
    ix, iy = rigid[:, 0], rigid[:, 1]
    X, Y = b.xy[0, ix], b.xy[1, ix]
    k = len(ix)
    rows = np.r_[free, ix, ix, iy, iy]
    cols = np.r_[np.arange(nf), np.full(k, nf), np.full(k, nf + 2), np.full(k, nf + 1), np.full(k, nf + 2)]
    vals = np.r_[np.ones(nf), np.ones(k), -(Y - P[1]), np.ones(k), X - P[0]]
    return coo_matrix((vals, (rows, cols)), shape=(b.ndofs, nf + 3)).tocsr(), nf


def _hinge_of(K, T, nf: int, P, ndofs: int) -> "LinearHinge":
    """The hinge's end compliance at P (unit end loads on the rigid end's three DOFs, symmetrised) and its
    rotation centre Q: where an end couple turns the end about."""
    from scipy.sparse.linalg import splu

    Kr = (T.T @ K @ T).tocsc()
    rhs = np.zeros((nf + 3, 3))
    rhs[nf:, :] = np.eye(3)
    C = splu(Kr).solve(rhs)[nf:, :]
    C = 0.5 * (C + C.T)
    cm = C[2, 2]
    Q = (P[0] - C[2, 1] / cm, P[1] + C[2, 0] / cm)
    return LinearHinge(1.0 / cm, (float(Q[0]), float(Q[1])), C, ndofs)


def hinge_linear(center, R, w, a0_deg, sweep_deg, E, nu, depth, across=4, along=None) -> LinearHinge:
    """One arc beam clamped at its start face, loaded on its rigid end face (linear elasticity)."""
    a0, sw = math.radians(a0_deg), math.radians(sweep_deg)
    b = beam(center, R, w, a0, sw, E, nu, depth, across, along)
    P = (center[0] + R * math.cos(a0 + sw), center[1] + R * math.sin(a0 + sw))
    T, nf = _rigid_T(b, b.start_dofs, b.end_dofs, P)
    return _hinge_of(b.K, T, nf, P, b.ndofs)


def _merge(parts):
    """One triangle mesh from several (points (2, n), triangles (3, m)), coincident points merged,
    every triangle counter-clockwise."""
    sk = _skfem()
    P = np.concatenate([p for p, _ in parts], axis=1)
    offs = np.cumsum([0] + [p.shape[1] for p, _ in parts])
    T = np.concatenate([t + o for (_, t), o in zip(parts, offs[:-1])], axis=1)
    from scipy.spatial import cKDTree

    edge = np.hypot(*(P[:, T[0]] - P[:, T[1]]))
    rep = np.arange(P.shape[1])
    for i, j in sorted(cKDTree(P.T).query_pairs(1e-6 * float(edge.min()))):
        rep[max(i, j)] = rep[min(i, j)]  # pairs come sorted, so a representative is final when used
    keep, inv = np.unique(rep, return_inverse=True)
    P, T = P[:, keep], inv[T]
    x, y = P[:, T]
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    T = np.where(area < 0, T[[0, 2, 1]], T)
    return sk.MeshTri(P, T)


def _grid(u, v, X):
    """Structured triangles over the grid u × v, mapped by X(U, V) -> (x, y)."""
    sk = _skfem()
    m = sk.MeshTri.init_tensor(u, v)
    return np.array(X(*m.p)), m.t


def _beam_and_pads(b, wp: float, g: float, across: int):
    """Mapped grids of one arc beam (an ArcBeam) and its two pads as memsyn draws them, and the pads'
    (end point, direction away from the beam)."""
    O = np.asarray(b.center_um, float)
    R, w = b.radius_um, b.width_um
    a, sw = math.radians(b.start_deg), math.radians(b.sweep_deg)
    e = a + sw
    sgn = math.copysign(1.0, sw)
    half, plen = max(wp, w) / 2, g + wp
    h_el = w / across
    rb = np.linspace(-w / 2, w / 2, across + 1)
    nout = max(1, int(math.ceil((half - w / 2) / h_el)))
    rho = np.unique(np.r_[np.linspace(-half, -w / 2, nout + 1), rb, np.linspace(w / 2, half, nout + 1)])
    lo, hi = min(a, e), max(a, e)
    along = max(8, int(math.ceil((hi - lo) * R / h_el / 2)))
    arc = _grid(np.linspace(lo, hi, along + 1), R + rb,
                lambda t, r: (O[0] + r * np.cos(t), O[1] + r * np.sin(t)))
    tau = np.linspace(0.0, plen, max(2, int(math.ceil(plen / (2 * h_el)))) + 1)
    pads = [(O + R * np.array([math.cos(phi), math.sin(phi)]), back) for phi, back in
            ((a, sgn * np.array([math.sin(a), -math.cos(a)])), (e, sgn * np.array([-math.sin(e), math.cos(e)])))]
    grids = [arc] + [_grid(tau, rho, lambda t, r, p=p, bk=bk, ph=ph: (p[0] + r * math.cos(ph) + t * bk[0],
                                                                      p[1] + r * math.sin(ph) + t * bk[1]))
                     for (p, bk), ph in zip(pads, (a, e))]
    return grids, pads, half, plen


def hinge_as_drawn(h, E: float, nu: float, depth: float, across: int = 3) -> tuple[LinearHinge, dict]:
    """One hinge as memsyn draws it (memsyn_cli.hinges.geometry): every beam of it (h.beams) and both of
    each beam's pads, the pads' material elastic too (roots and all). The pads at the beams' starts are
    clamped at their far ends, the pads at their ends are joined at their far ends to one rigid body,
    loaded there: the combined stiffness and centre of elastic weights of the beams in parallel, as
    drawn (the hub and frame that join the pads are rigid, as the beam model takes them)."""
    sk = _skfem()
    from skfem.models.elasticity import linear_elasticity

    grids, ends = [], []
    for b in h.beams:
        g_, pads, half, plen = _beam_and_pads(b, h.pad_width_um, h.gap_um, across)
        grids += g_
        ends.append((pads, half, plen))
    mesh = _merge(grids)
    basis = sk.Basis(mesh, sk.ElementVector(sk.ElementTriP2()))
    lam, mu = plane_stress(E, nu)
    K = sk.asm(linear_elasticity(lam, mu), basis) * depth
    ix, iy = basis.split_indices()
    loc = basis.doflocs[:, ix].T

    def far(end, back, half, plen):
        """The pad's far edge: at plen along its direction, within its width across."""
        side = np.array([-back[1], back[0]])
        k = (np.abs((loc - end) @ back - plen) <= 1e-7 * plen) & (np.abs((loc - end) @ side) <= half * (1 + 1e-9))
        return np.c_[ix[k], iy[k]]

    clamp = np.vstack([far(*pads[0], half, plen) for pads, half, plen in ends])
    rigid = np.vstack([far(*pads[1], half, plen) for pads, half, plen in ends])
    (end, back), plen = ends[0][0][1], ends[0][2]
    P = end + plen * back
    bm = Beam(basis, K, lam, mu, depth, clamp, rigid, basis.doflocs, basis.N)
    T, nf = _rigid_T(bm, clamp, rigid, P)
    return _hinge_of(K, T, nf, P, basis.N), {"mesh": mesh}


# ----------------------------------------------------------------------------- geometrically nonlinear

_I2 = np.eye(2)[:, :, None, None]


def _svk_forms(lam: float, mu: float):
    """Internal virtual work ∫ P : ∇v and its tangent, total Lagrangian St Venant–Kirchhoff."""
    from skfem import BilinearForm, LinearForm
    from skfem.helpers import ddot, grad, mul, trace, transpose

    def stress(w):
        F = w["u"].grad + _I2
        E = 0.5 * (mul(transpose(F), F) - _I2)
        S = lam * trace(E) * _I2 + 2 * mu * E
        return F, S

    @LinearForm
    def f_int(v, w):
        F, S = stress(w)
        return ddot(mul(F, S), grad(v))

    @BilinearForm
    def k_t(du, v, w):
        F, S = stress(w)
        G = grad(du)
        dE = 0.5 * (mul(transpose(G), F) + mul(transpose(F), G))
        dS = lam * trace(dE) * _I2 + 2 * mu * dE
        return ddot(mul(G, S) + mul(F, dS), grad(v))

    return f_int, k_t


class Fourbar:
    """A four-bar (or any linkage) whose hinge beams are nonlinear plane-stress continua and whose
    links are rigid bodies, driven by the rotation of one body (a pure torque: its pivot is free).

    bodies: reference points (nb, 2); beams: list of (Beam, body at the start face, body at the end
    face), -1 for the ground. `solve(theta)` returns the body dofs and the torque."""

    def __init__(self, refs, beams, driven: int, E: float, nu: float):
        self.refs = np.asarray(refs, float)
        self.beams = beams
        self.driven = driven
        lam, mu = plane_stress(E, nu)
        self.f_int, self.k_t = _svk_forms(lam, mu)
        nb = len(self.refs)
        off, self.inner = 3 * nb, []
        for b, _, _ in beams:
            face = np.r_[b.start_dofs.ravel(), b.end_dofs.ravel()]
            inner = np.setdiff1d(np.arange(b.ndofs), face)
            self.inner.append((inner, np.arange(off, off + len(inner))))
            off += len(inner)
        self.n = off
        self.z = np.zeros(off)

    def _full(self, z):
        """Each beam's full displacement, and the face maps for the chain rule."""
        out = []
        for (b, ia, ib), (inner, zi) in zip(self.beams, self.inner):
            u = np.zeros(b.ndofs)
            u[inner] = z[zi]
            faces = []
            for dofs, body in ((b.start_dofs, ia), (b.end_dofs, ib)):
                if body < 0:
                    continue
                ux, uy, th = z[3 * body:3 * body + 3]
                c, s = math.cos(th), math.sin(th)
                X = b.xy[:, dofs[:, 0]].T - self.refs[body]
                RX = np.c_[c * X[:, 0] - s * X[:, 1], s * X[:, 0] + c * X[:, 1]]
                u[dofs[:, 0]] = ux + RX[:, 0] - X[:, 0]
                u[dofs[:, 1]] = uy + RX[:, 1] - X[:, 1]
                faces.append((dofs, body, RX))
            out.append((u, faces))
        return out

    def _system(self, z):
        from scipy.sparse import coo_matrix
        from skfem import asm

        rows, cols, vals = [], [], []
        r = np.zeros(self.n)
        for ((b, _, _), (inner, zi)), (u, faces) in zip(zip(self.beams, self.inner), self._full(z)):
            ui = b.basis.interpolate(u)
            f = asm(self.f_int, b.basis, u=ui) * b.depth
            K = asm(self.k_t, b.basis, u=ui) * b.depth
            # T: full beam dofs from z (inner identity; faces from their body's 3 dofs)
            tr, tc, tv = list(inner), list(zi), [1.0] * len(inner)
            for dofs, body, RX in faces:
                k = 3 * body
                for comp, d in ((0, dofs[:, 0]), (1, dofs[:, 1])):
                    tr += list(d) + list(d)
                    tc += [k + comp] * len(d) + [k + 2] * len(d)
                    tv += [1.0] * len(d) + list(-RX[:, 1] if comp == 0 else RX[:, 0])
                # f · R″ X on θθ
                geo = -(f[dofs[:, 0]] @ RX[:, 0] + f[dofs[:, 1]] @ RX[:, 1])
                rows.append([k + 2]), cols.append([k + 2]), vals.append([geo])
            T = coo_matrix((tv, (tr, tc)), shape=(b.ndofs, self.n)).tocsr()
            r += T.T @ f
            Kz = (T.T @ K @ T).tocoo()
            rows.append(Kz.row), cols.append(Kz.col), vals.append(Kz.data)
        K = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(self.n, self.n)).tocsc()
        return r, K

    def guess(self, body_q, centrelines):
        """Start Newton from a beam solution: body dofs (nb, 3) and, per beam, its centreline nodes
        (X (n+1, 2) reference, U (n+1, 3) displacements and rotations) from the start face to the end
        face. A material point at offset ρ from the centreline moves with its section (Kirchhoff)."""
        z = self.z.copy()
        z[:3 * len(self.refs)] = np.asarray(body_q, float).ravel()
        for (b, _, _), (inner, zi), (X, U) in zip(self.beams, self.inner, centrelines):
            P = b.xy[:, b.start_dofs[:, 0]].mean(1)  # near the start face's middle
            seg = np.diff(X, axis=0)
            s_nodes = np.r_[0.0, np.cumsum(np.hypot(*seg.T))]
            loc = b.xy[:, inner].T
            # nearest centreline segment of every dof location, and its arc-length coordinate
            d = loc[:, None, :] - X[None, :-1, :]
            tlen = np.einsum("ijk,jk->ij", d, seg) / np.einsum("jk,jk->j", seg, seg)
            tcl = np.clip(tlen, 0.0, 1.0)
            foot = X[None, :-1, :] + tcl[..., None] * seg[None]
            j = np.argmin(np.hypot(*(loc[:, None, :] - foot).transpose(2, 0, 1)), axis=1)
            t = tcl[np.arange(len(loc)), j]
            base = foot[np.arange(len(loc)), j]
            off = loc - base
            ub = (1 - t)[:, None] * U[j] + t[:, None] * U[j + 1]
            c, s_ = np.cos(ub[:, 2]), np.sin(ub[:, 2])
            moved = base + ub[:, :2] + np.c_[c * off[:, 0] - s_ * off[:, 1], s_ * off[:, 0] + c * off[:, 1]]
            u = moved - loc
            comp = np.isin(inner, b.basis.split_indices()[1]).astype(int)  # 0: x dof, 1: y dof
            z[zi] = u[np.arange(len(inner)), comp]
            del P, s_nodes
        self.z = z

    def guess_from(self, m, state) -> None:
        """Start Newton from a state of memsyn's beam model m (memsyn_cli.validation.analysis.Model)
        of the same drawn device: its bodies and every beam's centreline (a start only)."""
        lines, base = [], 0
        for bl in m.device.beams:
            n = len(bl.mesh.X)
            lines.append((bl.mesh.X, state.nodes[base:base + n]))
            base += n
        self.guess(state.q[:3 * m.bodies.n].reshape(-1, 3), lines)

    def solve(self, theta: float, steps: int = 1, tol: float = 1e-10, max_iter: int = 30):
        """Turn the driven body to theta (rad) from the current state in `steps` increments.
        Returns (body dofs (nb, 3), torque µN·µm)."""
        from scipy.sparse.linalg import splu

        z = self.z.copy()
        k = 3 * self.driven + 2
        free = np.setdiff1d(np.arange(self.n), [k])
        scale = float(np.max(np.ptp(self.refs, axis=0))) if len(self.refs) > 1 else 1.0
        start = z[k]
        for j in range(1, steps + 1):
            z[k] = start + (theta - start) * j / steps
            for it in range(max_iter):
                r, K = self._system(z)
                Kf = K[free][:, free]
                dz = splu(Kf.tocsc()).solve(-r[free])
                z[free] += dz
                if np.max(np.abs(dz)) / scale <= tol:
                    break
            else:
                raise RuntimeError("continuum Newton did not converge")
        r, _ = self._system(z)
        self.z = z
        return z[:3 * len(self.refs)].reshape(-1, 3), float(r[k])


def fourbar_from(prb, hinges, E: float, nu: float, depth: float, across: int = 2, along=None) -> Fourbar:
    """The continuum four-bar of a drawn design (prb scaled as drawn, hinges as placed): bodies at each
    link's first joint, as memsyn_cli.validation.analysis.build places them; the input link driven."""
    names = [n for n, l in prb.links.items() if not l.ground and not l.virtual]
    idx = {n: i for i, n in enumerate(names)}
    refs = [prb.joints[prb.links[n].joints[0]].xy_um for n in names]
    beams = []
    for h in hinges:
        for a in h.beams:  # every beam of a multi-beam hinge, each joining the same two links
            b = beam(a.center_um, a.radius_um, a.width_um, math.radians(a.start_deg), math.radians(a.sweep_deg),
                     E, nu, depth, across, along)
            beams.append((b, idx.get(h.beam_link[0], -1), idx.get(h.beam_link[1], -1)))
    return Fourbar(refs, beams, idx["input"], E, nu)
