"""Rotary comb: concentric arc fingers about the input pivot, sized by the energy method.

The rotor (on the input link) carries a radial spoke with arc fingers on both sides: the fingers
on its counter-clockwise side enter a stator whose own fingers reach back from a spoke further
counter-clockwise (that comb pulls the rotor CCW), the mirror comb on the clockwise side pulls it
CW. Radially, n rotor fingers interleave with n + 1 stator fingers at gaps g. Angles are laid out
at the innermost radius r0 (the smallest, so every clearance is at least its nominal length further
out), relative to the rotor spoke, for the CCW comb (the CW comb is its mirror, with the motion
reversed):

    rotor fingers   h .. h + a                   (h: spoke half-width / r0)
    stator fingers  β0 = h + hi + tip .. β1 − h  (their tips clear the rotor spoke at the stroke's end hi)
    stator spoke    β1 = 2h + a + hi + tip       (the rotor tips clear it at hi)
    a = hi − t_on + tip + ov                     (engaged by ov already at t_on, where the comb starts pulling)

Per rotor finger of radius r the torque is ½ V² dC/dθ with dC/dθ = ε0 t [1/ln((r+w/2+g)/(r+w/2)) +
1/ln((r−w/2)/(r−w/2−g))] ≈ 2 ε0 t r / g, constant while engaged: the delivered torque does not
change over the stroke. The sizing takes the fewest fingers that deliver margin × the largest load at
max_voltage_V (fingers widened where they would buckle sideways, electrostatics.width_for_length).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from memsyn_cli.actuator import electrostatics as es
from memsyn_cli.checks import check

MAX_FINGERS = 5000


@dataclass(frozen=True)
class Comb:
    r0: float
    n: int
    w: float
    g: float
    h: float  # spoke half-angle at r0
    tip: float  # tip gap angle at r0
    a: tuple[float, float]  # rotor finger arc: CW comb, CCW comb (rad)
    reach: tuple[float, float]  # |hi| of each comb's direction (CW: −lo, CCW: hi)

    @property
    def rotor_radii(self) -> np.ndarray:
        return self.r0 + self.w + self.g + self.w / 2 + 2 * (self.w + self.g) * np.arange(self.n)

    @property
    def stator_radii(self) -> np.ndarray:
        return self.r0 + self.w / 2 + 2 * (self.w + self.g) * np.arange(self.n + 1)

    @property
    def r_out(self) -> float:
        return self.r0 + (2 * self.n + 1) * self.w + 2 * self.n * self.g

    def beta(self, side: int) -> tuple[float, float]:
        """(stator finger tips, stator spoke centre) of comb `side` (0 CW, 1 CCW), from the rotor spoke."""
        return self.h + self.reach[side] + self.tip, 2 * self.h + self.a[side] + self.reach[side] + self.tip

    def overlap(self, side: int, t: np.ndarray) -> np.ndarray:
        """Engaged arc (rad) of comb `side` at input rotations t (its own direction positive)."""
        return self.h + self.a[side] + t - self.beta(side)[0]

    def dC_dtheta(self, depth: float, fringe: float) -> float:
        r, w, g = self.rotor_radii, self.w, self.g
        out = sum(es.arc_face_dC(x + w / 2, x + w / 2 + g, depth, fringe) + es.arc_face_dC(x - w / 2 - g, x - w / 2, depth, fringe)
                  for x in r)
        return float(out)

    def side_matrix(self, side: int, t: float, depth: float, volts: float, fringe: float) -> np.ndarray:
        """2×2 negative stiffness (µN/µm) of comb `side` energised at `volts` and input rotation t."""
        lo = self.beta(side)[0]
        hi = self.h + self.a[side] + t
        if hi <= lo:
            return np.zeros((2, 2))
        faces = np.r_[self.rotor_radii - self.w / 2, self.rotor_radii + self.w / 2]
        return fringe * es.EPS0 * depth * volts ** 2 / self.g ** 3 * es.arc_side_matrix(faces, lo, hi)

    def tip_coefficient(self, depth: float, fringe: float) -> float:
        """Σ ε0 t w / r over the tip faces that close at the stroke's end (rotor tips and stator tips)."""
        radii = np.r_[self.rotor_radii, self.stator_radii]
        return float(fringe * es.EPS0 * depth * self.w * np.sum(1.0 / radii))


def angles(ctx, load, r0: float, w: float) -> dict:
    """The comb's angles at inner radius r0 for the motion of `load`, fingers of width w: their round
    caps (w/2 long each, memsyn_cli.actuator.drawing.finger) are no part of the overlap kept."""
    t = load.input_rad
    lo, hi = float(min(t.min(), 0.0)), float(max(t.max(), 0.0))
    pos, neg = t[load.load > 0], t[load.load < 0]
    on_ccw = float(min(0.0, pos.min())) if len(pos) else 0.0  # CCW comb pulls from here to hi
    on_cw = float(min(0.0, -neg.max())) if len(neg) else 0.0  # CW comb, in its own (reversed) direction
    h, tip, ov = ctx.spoke_um / 2 / r0, ctx.tip_um / r0, (ctx.spec.min_overlap_um + w) / r0
    a = (-lo - on_cw + tip + ov, hi - on_ccw + tip + ov)
    return dict(h=h, tip=tip, a=a, reach=(-lo, hi))


def radii(ctx) -> tuple[float, float]:
    """(rim radius, comb inner radius r0): the rim clears the input hinge by a trench, the comb the rim."""
    h = ctx.hinge
    p = np.asarray(ctx.pivot_um)
    if h is None:
        extent = 0.0
    else:
        beams = max(math.dist(p, b.center_um) + b.radius_um + b.width_um / 2 for b in h.beams)
        profiles = h.pin_radius_um + 2 * h.gap_um + h.socket_thickness_um
        extent = max(beams, profiles) + h.pad_width_um
    rim = extent + 2 * ctx.trench_um + ctx.spoke_um / 2
    return rim, rim + ctx.spoke_um / 2 + 2 * ctx.trench_um


def comb(ctx, load, r0: float, n: int) -> Comb | None:
    """The comb of n rotor fingers, its width widened until its longest finger keeps sideways stable at
    max_voltage_V; None when no width does (the finger's length grows with the width faster than it helps)."""
    V, g = ctx.spec.max_voltage_V, ctx.gap_um
    w = ctx.width_um
    for _ in range(60):
        ang = angles(ctx, load, r0, w)
        c = Comb(r0, n, w, g, ang["h"], ang["tip"], ang["a"], ang["reach"])
        length = c.r_out * max(c.a)  # the outermost finger, rotor or stator (both span a)
        need = es.width_for_length(length, g, V, ctx.E_MPa, ctx.spec.fringe_factor)
        if need <= w * (1 + 1e-9):
            return c
        w = need
        if w > 10 * c.r_out:
            return None
    return None


def _best(ctx, load, r0: float, torque: float):
    """(comb, reason): the fewest fingers that deliver `torque` at max V inside max_radius_um, or the
    strongest that fits and what stops it growing ("area" or "instability")."""
    V2, fringe = ctx.spec.max_voltage_V ** 2, ctx.spec.fringe_factor
    best, reason = None, "area"
    lo_n, hi_n = 1, MAX_FINGERS
    while lo_n <= hi_n:  # the gain grows with n while the comb fits and stays stable: bisect the smallest enough
        n = (lo_n + hi_n) // 2
        c = comb(ctx, load, r0, n)
        if c is None or c.r_out > ctx.spec.max_radius_um:
            reason = "instability" if c is None else "area"
            hi_n = n - 1
            continue
        if 0.5 * c.dC_dtheta(ctx.depth_um, fringe) * V2 >= torque:
            best, reason, hi_n = c, None, n - 1
        else:
            lo_n = n + 1
    if best is None:  # the strongest that fits (hi_n), and why one more finger does not
        nxt = comb(ctx, load, r0, hi_n + 1)
        reason = "instability" if nxt is None else "area"
        best = comb(ctx, load, r0, hi_n) if hi_n >= 1 else None
    return best, reason


def size(ctx, load):
    """The rotary comb for `load` (a torque on the input rotation): (Actuator fields, checks)."""
    if not load.rotary:
        from memsyn_cli.errors import InputError

        raise InputError("a rotary comb turns the input link: it needs validation.actuation torque or rotation, "
                         "not force (use actuator.kind: linear-comb)", "actuator.kind")
    spec, fringe, depth = ctx.spec, ctx.spec.fringe_factor, ctx.depth_um
    rim, r0 = radii(ctx)
    required = spec.margin * load.load
    peak = float(np.max(np.abs(required)))
    c, reason = _best(ctx, load, r0, peak)
    if c is None:
        return _unbuildable(ctx, load, required, r0)
    gain = 0.5 * c.dC_dtheta(depth, fringe)  # µN·µm / V²
    volts = math.sqrt(peak / gain) if peak > 0 else 0.0
    delivered = np.sign(required) * gain * volts ** 2
    needed = np.sqrt(np.abs(required) / gain)
    v_si, v_pi = _stability(ctx, load, c, volts)
    fits_v = volts <= spec.max_voltage_V * (1 + 1e-9)
    limit = None if fits_v else reason
    g = _geometry(ctx, c, rim, gain)
    checks = [check("actuator-load", fits_v,
                    f"rotary comb, {c.n} rotor fingers per direction on r {c.r0:.0f}–{c.r_out:.0f} µm (w {c.w:.2f}, "
                    f"gap {c.g:.2f} µm): {gain:.3g} µN·µm/V², {spec.margin:g} × the validated {peak / spec.margin:.4g} "
                    f"µN·µm at {volts:.1f} V" + ("" if fits_v else
                    f" > max_voltage_V {spec.max_voltage_V:g} V; limited by the {reason}: " + _advice(reason, spec))),
              _side_check(ctx, volts, v_si), _pull_in_check(volts, v_pi)]
    if not checks[1].passed and limit is None:
        limit = "instability"
    return dict(geometry=g, limit=limit, voltage_V=volts, required=required.tolist(), delivered=delivered.tolist(),
                voltage_needed_V=needed.tolist(), pull_in_V=_finite(v_pi), side_instability_V=_finite(v_si)), checks


def _advice(reason: str, spec) -> str:
    if reason == "area":
        return (f"more fingers do not fit inside max_radius_um {spec.max_radius_um:g} µm; raise it or "
                "max_voltage_V, or make the mechanism softer (narrower or longer hinges)")
    return ("fingers long enough for the stroke buckle sideways at max_voltage_V however wide; a smaller rotation "
            "(the motion or its margin), a wider finger_gap_um, or a softer mechanism")


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _stability(ctx, load, c: Comb, volts: float) -> tuple[float, float]:
    """(side instability V, tip pull-in V) of the comb that pulls, over the steps where it pulls."""
    fringe, depth, t = ctx.spec.fringe_factor, ctx.depth_um, load.input_rad
    v_si = math.inf
    if ctx.k_side is not None and volts > 0:
        K = ctx.k_side * np.eye(2)
        for side, sel in ((0, load.load < 0), (1, load.load > 0)):
            for x in (t[sel] if side else -t[sel]):
                v_si = min(v_si, es.side_instability_V(volts, K, c.side_matrix(side, float(x), depth, volts, fringe)))
    b = c.tip_coefficient(depth, fringe)
    ends = [int(np.argmax(t)), int(np.argmin(t))]
    v_pi = min(es.pull_in_V(load.stiffness_at(i), b, c.tip) for i in ends)
    return v_si, v_pi


def _side_check(ctx, volts: float, v_si: float):
    if ctx.k_side is None:
        return check("actuator-side-instability", False, "the input hinge has no translational stiffness to hold "
                     "the rotor centred (hinge record without translational_stiffness_uN_per_um)")
    ok = volts < v_si
    return check("actuator-side-instability", ok,
                 f"side instability at {v_si:.1f} V: the rotor stays centred up to there (input hinge {ctx.k_side:.4g} µN/µm against the "
                 f"fingers' 2 n ε0 t L V²/g³ over the engaged arc); drive {volts:.1f} V" +
                 ("" if ok else ": stiffer input hinge (hinges.type: multi-beam) or a wider finger_gap_um"))


def _pull_in_check(volts: float, v_pi: float):
    ok = volts < v_pi
    return check("actuator-pull-in", ok,
                 f"pull-in at {v_pi:.1f} V of the finger tips and spokes that close at the stroke's ends (the validated "
                 f"stiffness there); drive {volts:.1f} V" + ("" if ok else ": a larger actuator.tip_gap_um"))


def _geometry(ctx, c: Comb, rim: float, gain: float):
    from memsyn_cli.actuator.model import RotaryCombGeometry

    deg = math.degrees
    return RotaryCombGeometry(
        center_um=ctx.pivot_um, rotor_fingers=c.n, finger_radii_um=c.rotor_radii.tolist(), finger_width_um=c.w,
        finger_gap_um=c.g, inner_radius_um=c.r0, outer_radius_um=c.r_out,
        rotor_span_deg=(deg(c.a[0]), deg(c.a[1])), overlap_deg=(deg(float(c.overlap(0, 0.0))), deg(float(c.overlap(1, 0.0)))),
        spoke_deg=0.0, stator_spoke_deg=(-deg(c.beta(0)[1]), deg(c.beta(1)[1])), rim_radius_um=rim, rim_deg=(0.0, 0.0),
        spoke_width_um=ctx.spoke_um, tip_gap_deg=deg(c.tip), pad_um=ctx.spec.pad_um, torque_per_V2_uNum=gain)


def _unbuildable(ctx, load, required, r0):
    """No comb at all: even one finger pair does not fit or buckles."""
    from memsyn_cli.actuator.model import RotaryCombGeometry

    g = RotaryCombGeometry(center_um=ctx.pivot_um, rotor_fingers=0, finger_radii_um=[], finger_width_um=ctx.width_um,
                           finger_gap_um=ctx.gap_um, inner_radius_um=r0, outer_radius_um=r0, rotor_span_deg=(0.0, 0.0),
                           overlap_deg=(0.0, 0.0), spoke_deg=0.0, stator_spoke_deg=(0.0, 0.0), rim_radius_um=r0,
                           rim_deg=(0.0, 0.0), spoke_width_um=ctx.spoke_um, tip_gap_deg=0.0, pad_um=ctx.spec.pad_um,
                           torque_per_V2_uNum=0.0)
    detail = (f"no rotary comb fits: one finger pair at r0 {r0:.0f} µm is beyond max_radius_um "
              f"{ctx.spec.max_radius_um:g} µm or buckles sideways at max_voltage_V; " + _advice("area", ctx.spec))
    return (dict(geometry=g, limit="area", voltage_V=None, required=required.tolist(),
                 delivered=[0.0] * len(required)), [check("actuator-load", False, detail)])
