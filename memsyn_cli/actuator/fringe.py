"""The comb's fringe factor from a 2-D electrostatic finite-element model of one finger pair (scikit-fem).

The cross-section of an engaged comb, across the fingers (y) and through the depth (z): a periodic
cell from the rotor finger's centreline (y = 0) to the stator finger's (y = w/2 + g + w/2), both
symmetry planes (zero normal field), the fingers t deep, open above and below to |z| = `far` × t
(zero normal field there too: no substrate; a grounded handle wafer under SOI's oxide would take field
from the side gaps and is not modelled). Laplace's equation with φ = 1 on the rotor and 0 on the stator,
quadratic triangles on a tensor grid that has the conductors' edges as grid lines; the conductors' own
nodes are held at their potential, so only the air carries field. Per unit length of engaged finger and
per side, C' = ε0 ∫ |∇φ|² (energy 2W/V²) against the plates' ε0 t / g: their ratio is the fringe factor.
The fringe adds a length-independent ε0·c per side, so C' = ε0 (t/g + c) when t ≫ g.
"""

from __future__ import annotations

import numpy as np


def _axis(edges: list[float], h: float) -> np.ndarray:
    """Grid coordinates through every edge, at most h apart, graded 4× finer next to each edge."""
    pts = []
    for a, b in zip(edges[:-1], edges[1:]):
        n = max(4, int(np.ceil((b - a) / h)))
        s = np.linspace(0.0, 1.0, n + 1)
        s = 0.5 - 0.5 * np.cos(np.pi * s)  # cosine spacing: fine at both ends (the corners' singular field)
        pts.append(a + (b - a) * s[:-1])
    pts.append(np.array([edges[-1]]))
    return np.concatenate(pts)


def side_capacitance(width: float, gap: float, depth: float, h: float = 0.5, far: float = 3.0) -> float:
    """C' per side per unit length (pF/µm) of a finger between two stator fingers, by FE (see module)."""
    from skfem import Basis, BilinearForm, ElementTriP2, MeshTri, condense, solve
    from skfem.helpers import dot, grad

    from memsyn_cli.actuator.electrostatics import EPS0

    y_r, y_s, y_end = width / 2, width / 2 + gap, width + gap
    z0, z1 = -far * depth, (1 + far) * depth
    y = _axis([0.0, y_r, y_s, y_end], h)
    z = _axis([z0, 0.0, depth, z1], max(h, depth / 40))
    mesh = MeshTri.init_tensor(y, z)
    basis = Basis(mesh, ElementTriP2())

    @BilinearForm
    def laplace(u, v, w):
        return dot(grad(u), grad(v))

    K = laplace.assemble(basis)
    X = basis.doflocs
    inside_z = (X[1] >= -1e-9) & (X[1] <= depth + 1e-9)
    rotor = inside_z & (X[0] <= y_r + 1e-9)
    stator = inside_z & (X[0] >= y_s - 1e-9)
    phi = np.zeros(basis.N)
    phi[rotor] = 1.0
    fixed = np.nonzero(rotor | stator)[0]
    phi = solve(*condense(K, x=phi, D=fixed))
    return EPS0 * float(phi @ (K @ phi))


def fringe_factor(width: float, gap: float, depth: float, h: float = 0.5) -> float:
    """C'_FE / (ε0 t / g): the comb's capacitance against the parallel plates (one finger pair side)."""
    from memsyn_cli.actuator.electrostatics import EPS0

    return side_capacitance(width, gap, depth, h) / (EPS0 * depth / gap)
