"""Closed forms of comb drives by the energy method (units: µm, µN, V; capacitance in pF = µN·µm/V²).

A conductor pair at potential difference V stores W = ½ C V²; at constant voltage the force along
a coordinate x is ∂W/∂x = ½ V² ∂C/∂x. For two parallel sidewalls of depth t at gap g facing over a
length L, C = ε0 t L / g (the plates alone; `fringe` multiplies it, 1 = no fringe field). Hence:

- comb finger, both sidewalls engaged: F = ½ V² · 2 ε0 t / g = ε0 t V² / g, independent of the overlap
  (W. C. Tang, T.-C. H. Nguyen, R. T. Howe, "Laterally driven polysilicon resonant microstructures",
  Sensors and Actuators 20, 1989);
- concentric arc faces (radii a < b = a + g) over an angle φ: C = ε0 t φ / ln(b / a) exactly, so the
  torque per face is ½ V² ε0 t / ln(b / a) ≈ ½ V² ε0 t r / g;
- sideways, C = ε0 t L / (g − δ) gives the negative stiffness −∂²W/∂δ² = ε0 t L V² / g³ per face, and
  a finger between two gaps 2 ε0 t L V² / g³ (R. Legtenberg, A. W. Groeneveld, M. Elwenspoek, "Comb-drive
  actuators for large displacements", J. Micromech. Microeng. 6, 1996);
- a gap that closes (parallel plate on a spring k) pulls in at one third of the gap:
  V = √(8 k g³ / (27 ε0 A)); a rotation ψ closing faces of area Aₖ at radius rₖ is the same with
  k → the torsional stiffness and ε0 A / g³ → Σ ε0 Aₖ / rₖ / ψ³ (the gap of face k is rₖ ψ).
"""

from __future__ import annotations

import math

import numpy as np

EPS0 = 8.8541878128e-6  # vacuum permittivity, pF/µm (CODATA 2018: 8.8541878128e-12 F/m)
CANTILEVER_ROOT4 = 1.8750410 ** 4  # β⁴L⁴ of a clamped-free beam's first mode: 12.362


def arc_face_dC(r_in: float, r_out: float, depth: float, fringe: float = 1.0) -> float:
    """dC/dφ (pF/rad) of two concentric arc faces at radii r_in < r_out: ε0 t / ln(r_out / r_in).

    >>> round(arc_face_dC(1000.0, 1005.0, 50.0) / (EPS0 * 50.0 * 1002.5 / 5.0), 6)  # 1 − (g/r)²/12
    0.999998
    """
    return fringe * EPS0 * depth / math.log(r_out / r_in)


def finger_force(depth: float, gap: float, volts: float, fringe: float = 1.0) -> float:
    """Force (µN) of one engaged finger between two gaps: ε0 t V² / g."""
    return fringe * EPS0 * depth * volts ** 2 / gap


def side_stiffness_per_length(depth: float, gap: float, volts: float, fringe: float = 1.0) -> float:
    """Negative lateral stiffness per µm of engaged finger (µN/µm²), both gaps: 2 ε0 t V² / g³."""
    return 2 * fringe * EPS0 * depth * volts ** 2 / gap ** 3


def arc_side_matrix(radii: np.ndarray, a0: float, a1: float) -> np.ndarray:
    """Σ r ∫ e_r e_rᵀ dα over arc faces at `radii` between angles a0 < a1 (µm): multiply by
    ε0 t V² / g³ for the faces' 2×2 negative stiffness against a translation (exact for arcs)."""
    d, s2, c2 = a1 - a0, math.sin(2 * a1) - math.sin(2 * a0), math.cos(2 * a1) - math.cos(2 * a0)
    m = np.array([[d / 2 + s2 / 4, -c2 / 4], [-c2 / 4, d / 2 - s2 / 4]])
    return float(np.sum(radii)) * m


def stable_finger_length(width: float, gap: float, volts: float, E: float, fringe: float = 1.0) -> float:
    """Longest cantilever finger (µm) that does not buckle sideways between its two gaps at `volts`: a
    beam on a foundation of negative stiffness k per length is unstable when k L⁴ / EI exceeds the
    clamped-free eigenvalue 1.8751⁴ (EI = E t w³ / 12; the depth t cancels with k's). Conservative:
    the whole finger taken as engaged."""
    k_over_t = 2 * fringe * EPS0 * volts ** 2 / gap ** 3
    return (CANTILEVER_ROOT4 * E * width ** 3 / 12 / k_over_t) ** 0.25


def width_for_length(length: float, gap: float, volts: float, E: float, fringe: float = 1.0) -> float:
    """The narrowest finger of `length` that keeps sideways stable at `volts` (inverse of the above)."""
    k_over_t = 2 * fringe * EPS0 * volts ** 2 / gap ** 3
    return (12 * k_over_t * length ** 4 / (CANTILEVER_ROOT4 * E)) ** (1 / 3)


def pull_in_V(stiffness: float, b_coeff: float, gap: float) -> float:
    """Pull-in voltage of a gap-closing pair: √(8 k g³ / (27 B)) with B = ε0 A (plates) or Σ ε0 Aₖ / rₖ
    (a rotation closing faces at radii rₖ; then k is torsional and g an angle).

    >>> round(pull_in_V(1.0, EPS0 * 100.0, 2.0), 2)  # k = 1 µN/µm, A = 100 µm², g = 2 µm
    51.74
    """
    if b_coeff <= 0:
        return math.inf
    return math.sqrt(8 * stiffness * gap ** 3 / (27 * b_coeff)) if stiffness > 0 else 0.0


def side_instability_V(volts: float, k_susp: np.ndarray, k_el: np.ndarray) -> float:
    """The voltage at which K_susp − (V/volts)² K_el first loses positive definiteness, K_el the
    electrostatic negative stiffness at `volts`: V = volts / √λmax(K_susp⁻¹ K_el) (both 2×2, symmetric)."""
    lam = np.linalg.eigvals(np.linalg.solve(np.asarray(k_susp, float), np.asarray(k_el, float))).real.max()
    return math.inf if lam <= 0 else volts / math.sqrt(lam)
