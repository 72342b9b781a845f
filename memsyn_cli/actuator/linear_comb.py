"""Linear comb: straight fingers pulling along a line, closed-form sizing (not drawn).

Two combs push and pull (one per direction). On a rotary input it pulls the input link tangentially
at `lever_um` from the pivot (the coupling, a slider or a flexure rack, is not drawn), so the force is
load / lever and the stroke lever × the rotation; on a force-driven device it takes the force and its
displacement as validated. n engaged fingers give F = n ε0 t V² / g (electrostatics.finger_force);
each finger is as long as its stroke plus the tip gap and the overlap kept at the stroke's start.
Side pull-in: the input hinge's softest translational stiffness against 2 n ε0 t L V² / g³ at the
largest overlap L; pull-in of the tips that close on the opposite comb's base at the stroke's end.
"""

from __future__ import annotations

import math

import numpy as np

from memsyn_cli.actuator import electrostatics as es
from memsyn_cli.checks import check


def motion(ctx, load) -> tuple[np.ndarray, np.ndarray, float | None]:
    """(force µN, displacement µm, lever or None) per step at the actuator."""
    if load.rotary:
        return load.load / ctx.lever_um, load.drive * ctx.lever_um, ctx.lever_um
    return load.load, load.drive, None


def size(ctx, load):
    from memsyn_cli.actuator.model import LinearCombGeometry

    spec, fringe, depth, g, V = ctx.spec, ctx.spec.fringe_factor, ctx.depth_um, ctx.gap_um, ctx.spec.max_voltage_V
    force, x, lever = motion(ctx, load)
    required = spec.margin * force
    peak = float(np.max(np.abs(required)))
    stroke = float(max(x.max(), -x.min(), 0.0))
    length = stroke + ctx.tip_um + spec.min_overlap_um
    w = max(ctx.width_um, es.width_for_length(length, g, V, ctx.E_MPa, fringe))
    per = es.finger_force(depth, g, 1.0, fringe)  # µN / V² per engaged finger
    n = max(1, math.ceil(peak / (per * V ** 2))) if peak > 0 else 1
    fits_n = n <= spec.max_fingers
    n = min(n, spec.max_fingers)
    volts = math.sqrt(peak / (n * per)) if peak > 0 else 0.0
    fits_v = fits_n and volts <= V * (1 + 1e-9)
    unit_scale = lever or 1.0  # back to the validated load's unit
    delivered = np.sign(required) * n * per * volts ** 2 * unit_scale
    v_si = math.inf
    if ctx.k_side is not None and volts > 0:
        k_el = n * es.side_stiffness_per_length(depth, g, volts, fringe) * (stroke + spec.min_overlap_um)
        v_si = volts * math.sqrt(ctx.k_side / k_el)
    k_end = max(load.stiffness_at(int(np.argmax(x))), load.stiffness_at(int(np.argmin(x)))) / (lever or 1.0) ** 2
    v_pi = es.pull_in_V(k_end, fringe * es.EPS0 * depth * w * (2 * n + 1), ctx.tip_um)
    geom = LinearCombGeometry(fingers=n, finger_length_um=length, finger_width_um=w, finger_gap_um=g, stroke_um=stroke,
                              lever_um=lever, force_per_V2_uN=n * per)
    checks = [check("actuator-load", fits_v,
                    f"linear comb, {n} fingers {length:.0f} µm long (w {w:.2f}, gap {g:.2f} µm, stroke {stroke:.1f} µm): "
                    f"{spec.margin:g} × {peak / spec.margin:.4g} µN at {volts:.1f} V" + ("" if fits_v else
                    (f"; needs more than max_fingers {spec.max_fingers} (the area)" if not fits_n else
                     f" > max_voltage_V {V:g} V (the load)"))),
              check("actuator-side-instability", volts < v_si,
                    f"side instability at {v_si:.1f} V (input hinge {ctx.k_side or 0:.4g} µN/µm against "
                    f"2 n ε0 t L V²/g³); drive {volts:.1f} V" + ("" if volts < v_si else
                    ": a stiffer input hinge (hinges.type: multi-beam), fewer longer-gapped fingers (finger_gap_um)")),
              check("actuator-pull-in", volts < v_pi, f"tips closing at the stroke's end pull in at {v_pi:.1f} V; "
                    f"drive {volts:.1f} V" + ("" if volts < v_pi else ": a larger actuator.tip_gap_um"))]
    limit = None if fits_v else ("area" if not fits_n else "load")
    if limit is None and not all(c.passed for c in checks):
        limit = "instability"
    return dict(geometry=geom, limit=limit, voltage_V=volts, required=(required * unit_scale).tolist(),
                delivered=delivered.tolist(), voltage_needed_V=np.sqrt(np.abs(required) / (n * per)).tolist(),
                pull_in_V=v_pi if math.isfinite(v_pi) else None,
                side_instability_V=v_si if math.isfinite(v_si) else None), checks


def draw_comb(fingers: int, length: float, width: float, gap: float, overlap: float, backbone: float = 10.0):
    """(rotor, stator) shapely polygons of a straight comb at rest, moving along +x into the stator: the
    rotor's n fingers on a backbone at x ≤ 0, the stator's n + 1 fingers on a backbone beyond, engaged by
    `overlap` (µm). Not placed on a mask: for the closed forms' checks and for review."""
    from shapely.geometry import box
    import shapely

    pitch = 2 * (width + gap)
    ys = (np.arange(fingers) + 0.5) * pitch  # rotor finger centres; stator fingers at ys ± pitch/2
    height = fingers * pitch
    x_tip = length
    rotor = [box(-backbone, -width / 2, 0.0, height + width / 2)]
    rotor += [box(0.0, y - width / 2, x_tip, y + width / 2) for y in ys]
    s0 = x_tip - overlap  # stator tips
    s1 = s0 + length  # stator backbone
    stator = [box(s1, -width / 2 - pitch, s1 + backbone, height + width / 2 + pitch)]
    stator += [box(s0, y - width / 2, s1, y + width / 2) for y in np.arange(fingers + 1) * pitch]
    return shapely.union_all(rotor), shapely.union_all(stator)
