"""Linear (Euler–Bernoulli) analysis of a clamped curved beam under an end wrench, seed Eqs. (1)-(3).

The free end section is loaded by a wrench w = (F_x, F_y, M) with M taken about a reference
point P (the end midpoint L by default). At the section at s the internal forces are

    m(s) = M + (x_P - x) F_y - (y_P - y) F_x      bending moment
    N(s) = F · t(s),   T(s) = F · n(s)             axial and shear force (t tangent, n normal)

and by Castigliano's theorem (complementary energy ½∫ m²/EI + N²/EA + χT²/GA ds) the
displacement (u_x, u_y) of P, moving with the end section, and its rotation θ are C_P · w with

    C_P = ∫ b bᵀ ds/EI + ∫ t̂ t̂ᵀ ds/EA + χ ∫ n̂ n̂ᵀ ds/GA,   b = (-(y_P - y), x_P - x, 1),

t̂ = (t, 0), n̂ = (n, 0). For a pure couple at P = L this is exactly seed Eqs. (1)-(3):
θ = M∫ds/EI, Δx = -M∫(y_L - y) ds/EI, Δy = M∫(x_L - x) ds/EI (the seed's M has the opposite sign).

At the centre of elastic weights C the coupling terms ∫ξ dw, ∫η dw vanish (ξ, η = r - C),
so C_C = [[K, 0], [0, W]]: a pure couple turns the end about C, and a force F through a point Q
turns it about P0 = C + ẑ × (K F)/(W (Q - C) × F), which for the bending terms alone is the
classical antipole of F's line with respect to the ellipse of elasticity (Culmann, Ritter).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from memsyn_cli.mechanics.beam import Beam, elastic_center, elastic_weight


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def compliance(beam: Beam, point=None, axial: bool = True, shear: bool = True, shear_factor: float = 1.2) -> np.ndarray:
    """3x3 compliance of the end section at reference point P (default: the free end L).

    Order (u_x, u_y, θ) against (F_x, F_y, M about P); µm/µN, µm/(µN·µm) = rad/µN, rad/(µN·µm).
    """
    P = beam.end if point is None else np.asarray(point, float)
    dw = beam.ds / beam.EI
    b = np.c_[-(P[1] - beam.xy[:, 1]), P[0] - beam.xy[:, 0], np.ones(len(dw))]
    C = (b * dw[:, None]).T @ b
    if axial or shear:
        t = np.c_[np.cos(beam.theta), np.sin(beam.theta)]
        n = np.c_[-t[:, 1], t[:, 0]]
        if axial:
            C[:2, :2] += (t * (beam.ds / beam.EA)[:, None]).T @ t
        if shear:
            C[:2, :2] += shear_factor * (n * (beam.ds / beam.GA)[:, None]).T @ n
    return C


def end_displacement(beam: Beam, wrench, point=None, **terms) -> np.ndarray:
    """(u_x, u_y, θ) of the reference point P (default L) under the end wrench (F_x, F_y, M about P)."""
    return compliance(beam, point, **terms) @ np.asarray(wrench, float)


def transfer(C_P: np.ndarray, P, Q) -> np.ndarray:
    """The compliance at Q from the compliance at P (rigid end section): C_Q = Tᵀ C_P T."""
    dx, dy = np.asarray(Q, float) - np.asarray(P, float)
    # A wrench (F, M_Q) at Q is (F, M_Q + (Q - P) × F) at P; P's motion moves Q by θ ẑ × (Q - P).
    T = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-dy, dx, 1.0]])
    return T.T @ C_P @ T


def rotation_centre(point, displacement) -> np.ndarray | None:
    """Instantaneous centre of a small rigid motion: P + ẑ × u_P / θ (None for a translation)."""
    ux, uy, th = displacement
    if th == 0.0 or abs(th) * 1e15 < np.hypot(ux, uy):
        return None
    return np.asarray(point, float) + np.array([-uy, ux]) / th


@dataclass(frozen=True)
class ElasticEllipse:
    """The ellipse of elasticity of the beam about its centre of elastic weights."""

    center: np.ndarray  # C, µm
    weight: float  # W = ∫ds/EI, rad/(µN·µm)
    compliance: np.ndarray  # 3x3 at C (decoupled)
    axes: np.ndarray  # (2, 2) columns: unit principal directions (the compliance at C is diagonal along them)
    principal_compliance: np.ndarray  # (2,) µm/µN for a force along each axis
    inertia: np.ndarray  # (2, 2) G = (1/W) ∫ (r - C)(r - C)ᵀ dw, µm² (bending weights only)

    @property
    def principal_axis_deg(self) -> float:
        return float(np.degrees(np.arctan2(self.axes[1, 0], self.axes[0, 0])) % 180.0)

    @property
    def radii_um(self) -> np.ndarray:
        """Semi-axes: radii of gyration of the weights, sqrt(eig(G)), along the principal axes."""
        return np.sqrt(np.clip(np.einsum("ji,jk,ki->i", self.axes, self.inertia, self.axes), 0, None))


def elastic_ellipse(beam: Beam, **terms) -> ElasticEllipse:
    C = elastic_center(beam)
    W = elastic_weight(beam)
    CC = compliance(beam, C, **terms)
    lam, vec = np.linalg.eigh(CC[:2, :2])
    d = beam.xy - C
    dw = beam.ds / beam.EI
    G = (d * dw[:, None]).T @ d / W
    return ElasticEllipse(C, W, CC, vec, lam, G)


def force_pole(ellipse: ElasticEllipse, through, force) -> np.ndarray | None:
    """Rotation centre of the end under a force F whose line passes through `through` (linear theory)."""
    F = np.asarray(force, float)
    M_C = float(_cross(np.asarray(through, float) - ellipse.center, F))
    u = ellipse.compliance @ np.r_[F, M_C]
    return rotation_centre(ellipse.center, u)


def antipole(ellipse: ElasticEllipse, through, direction) -> np.ndarray | None:
    """Classical antipole of a line with respect to the central ellipse of inertia of the weights.

    Line {p: n·(p - C) = d} (n unit normal, d > 0) -> antipole C - G n / d. None if the line
    passes through C (its antipole is at infinity: the force then only translates C).
    """
    e = np.asarray(direction, float) / np.hypot(*direction)
    n = np.array([-e[1], e[0]])
    d = float(n @ (np.asarray(through, float) - ellipse.center))
    if d < 0:
        n, d = -n, -d
    if d == 0.0:
        return None
    return ellipse.center - ellipse.inertia @ n / d


def translational_stiffness(beam: Beam, **terms) -> np.ndarray:
    """Principal translational stiffnesses (soft, stiff) of the end section at the centre of elastic
    weights, µN/µm: the inverse of the decoupled translational block of C_C. How well a hinge keeps its
    centre under a joint force (DESIGN.md §6): a uniform semicircle's soft axis is its axis of symmetry,
    compliance πR³/(2EI) in bending (plus the axial and shear terms)."""
    lam = np.linalg.eigvalsh(compliance(beam, elastic_center(beam), **terms)[:2, :2])
    return np.sort(1.0 / lam)


def parallel(compliances: list[np.ndarray]) -> np.ndarray:
    """Several beams joining the same two rigid bodies, each compliance taken at one common point P:
    their stiffnesses add, C = (Σ C_i⁻¹)⁻¹."""
    return np.linalg.inv(sum(np.linalg.inv(c) for c in compliances))


def centre_of(C_P: np.ndarray, P) -> np.ndarray:
    """Where a pure couple turns the end section about, from its compliance at P: the point where the
    translation-rotation coupling vanishes (the centre of elastic weights of one beam; of beams in
    parallel, the centroid of their centres weighted by their translational stiffnesses)."""
    c = rotation_centre(P, C_P @ np.array([0.0, 0.0, 1.0]))
    return np.asarray(P, float) if c is None else c
