"""Electrothermal chevron (bent-beam) actuator: closed-form sizing (not drawn).

n pairs of beams of length L, cross-section A = w t, inclined at θ to the line of their anchors, heated
by a mean ΔT: each expands by α ΔT L and, pinned at the apex, pushes it out by δ0 = α ΔT L / sin θ
(kinematics of the pair); held at the apex the pairs push F_b = 2 n E A α ΔT sin θ; their stiffness
along the apex is k = 2 n E A sin²θ / L, so at a stroke s they push F = F_b − k s (J. R. Que, J.-S. Park,
Y. B. Gianchandani, "Bent-beam electrothermal actuators — Part I", JMEMS 10(2), 2001). Per pair
and stroke s the force is largest at sin θ* = α ΔT L / (2 s), kept between √(α ΔT) (below it δ0 > L sin θ:
the beams would straighten, and the kinematics no longer hold) and the steepest angle allowed.
Power: a beam Joule-heated along its length and cooled through its two anchors has a mean rise
ΔT = P L / (12 κ A), so P = 12 κ A ΔT / L per beam (conduction only: air adds more).
Silicon: α = 2.6e-6 /K, κ = 148 W/(m K) at room temperature (both change with temperature).
"""

from __future__ import annotations

import math

import numpy as np

from memsyn_cli.checks import check

ALPHA_SI = 2.6e-6  # 1/K, silicon at 300 K (Okada & Tokumaru, J. Appl. Phys. 56, 1984)
KAPPA_SI = 148.0  # W/(m K), silicon at 300 K


def size(ctx, load):
    from memsyn_cli.actuator.linear_comb import motion
    from memsyn_cli.actuator.model import ChevronGeometry

    spec = ctx.spec
    force, x, lever = motion(ctx, load)
    required = spec.margin * force
    peak = float(np.max(np.abs(required)))
    stroke = float(max(x.max(), -x.min(), 0.0))
    L, dT = spec.chevron_beam_length_um, spec.max_temperature_rise_K
    w = spec.chevron_beam_width_um or 2 * ctx.min_line_um
    A, E, aT = w * ctx.depth_um, ctx.E_MPa, ALPHA_SI * dT
    s_opt = aT * L / (2 * stroke) if stroke > 0 else 1.0
    # the pair stays bent (its apex never passes the anchors' line, δ0 ≤ L sin θ) only for sin²θ ≥ α ΔT
    sin_t = min(max(s_opt, math.sqrt(aT)), math.sin(math.radians(spec.chevron_max_angle_deg)))
    per_pair = 2 * E * A * (aT * sin_t - stroke * sin_t ** 2 / L)  # µN at the full stroke
    free = aT * L / sin_t
    reach = per_pair > 0
    n = max(1, math.ceil(peak / per_pair)) if reach and peak > 0 else 1
    fits_n = reach and n <= spec.max_chevron_pairs
    n = min(n, spec.max_chevron_pairs)
    Fb, k = 2 * n * E * A * aT * sin_t, 2 * n * E * A * sin_t ** 2 / L
    scale = lever or 1.0
    delivered = np.sign(required) * np.maximum(Fb - k * np.abs(x), 0.0) * scale
    power = 2 * n * 12 * KAPPA_SI * (A / L) * 1e-6 * dT * 1e3  # mW (A/L in µm → m)
    limit = None if fits_n else ("stroke" if not reach else "area")
    geom = ChevronGeometry(beam_pairs=n, beam_length_um=L, beam_width_um=w, angle_deg=math.degrees(math.asin(sin_t)),
                           temperature_rise_K=dT, blocked_force_uN=Fb, free_stroke_um=free, stroke_um=stroke,
                           lever_um=lever)
    detail = (f"chevron, {n} beam pairs {L:g} × {w:g} µm at {math.degrees(math.asin(sin_t)):.2f}°, ΔT {dT:g} K: "
              f"blocked {Fb:.4g} µN, free stroke {free:.1f} µm, {power:.1f} mW; needs {spec.margin:g} × "
              f"{peak / spec.margin:.4g} µN at {stroke:.1f} µm")
    if not reach:
        detail += (f"; the stroke {stroke:.1f} µm is beyond what beams of {L:g} µm at ΔT {dT:g} K push against "
                   "any load (the stroke): longer chevron_beam_length_um, a shorter lever_um, or a comb")
    elif not fits_n:
        detail += f"; needs more than max_chevron_pairs {spec.max_chevron_pairs} (the area)"
    return dict(geometry=geom, limit=limit, voltage_V=None, required=(required * scale).tolist(),
                delivered=delivered.tolist(), power_mW=power), [check("actuator-load", fits_n, detail)]
