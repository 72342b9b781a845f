"""The design loop past the linkage (DESIGN.md §1): one readable iteration from a PRB linkage to a device.

    for each candidate (drawn scale, hinge variant), cheapest judgement first:
        place the hinges on the scaled linkage   -> hinge checks (strain, range, centre, drift: no polygons)
        draw the device (coarse arcs)            -> fit checks on the polygons (bodies, trenches, collisions)
        validate the drawn device                -> the device's own motion against the spec's budget
        (function generators: compensate the synthesis for the device's error, and validate again)
        draw it at the spec's arc tolerance      -> the layout that would be written (only what passed)
        stop at the first candidate that passes; otherwise change what the loop may change and go round

What the loop may change:
- the drawn scale, for a task of angles only (memsyn_cli.scale: positions are the user's). Once a
  validated device misses its target, the loop jumps to the scale the error asks for (the error
  falls as a power of the scale, measured from the validated rounds) instead of trying every one;
- the hinge variant: the arc's sweep, when the spec does not fix it. A longer sweep fits the
  same profiles into a smaller radius, and the hinge keeps its centre better under the joint
  forces: its translational stiffness grows against its rotational one (docs/design-loop.md);
- the hinge sizes, from what the validation measured (`learn`): a beam strained beyond the limit
  by the joint forces is lengthened, a pin that meets its socket gets a wider clearance;
- the linkage itself, for a function generator (Freudenstein): compliance-compensated synthesis
  (`_compensate`, maths in memsyn_cli.kinematics.compensate) shifts the synthesis's output targets by
  the drawn device's error at the precision points and re-synthesises, re-places, redraws and
  re-validates, so that the device, not its linkage, passes through the spec's points.
Every round is recorded (`design_loop[]` in design.json): what changed, its figures, how far it
got and why it went on or stopped. Where nothing passes at the size asked for, a failed `scale`
check says what would make it fit (larger poses by a factor, a shallower etch, a thinner beam);
where no drawn device meets its budget, a failed `design-loop` check names what limits it.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Literal

import numpy as np

from pydantic import Field

from memsyn_cli import scale as scales
from memsyn_cli.checks import Check, check
from memsyn_cli.hinges import substitute
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.kinematics import compensate as comp_
from memsyn_cli.layout import build
from memsyn_cli.prb import PrbLinkage
from memsyn_cli.spec.base import Strict

# hinge variants the loop may try when the spec leaves hinges.sweep_deg alone, the one that keeps its centre
# best first (the longer sweep: a smaller arc for the same profiles, stiffer in translation); the semicircle
# where it does not fit (a variant failing a check no scale mends is dropped for every scale)
SWEEPS_DEG = (220.0, 180.0)
COARSE_TOL_UM = 0.05  # judging fit needs no 10 nm arcs; the drawn layout does


class LoopRound(Strict):
    """One round of the design loop, as design.json `design_loop[]` records it."""

    round: int
    scale: float
    sweep_deg: float
    changed: str  # what this round changed from the one before
    reached: Literal["hinges", "drawn", "validated"]  # the last stage it was judged at
    passed: bool
    failed: list[str] = Field(default_factory=list)  # the checks that stopped it
    figures: dict[str, float] = Field(default_factory=dict)
    stop: str = ""  # why the loop went on, or stopped, after this round


@dataclass(frozen=True)
class Outcome:
    scale: float
    hinges: list[Hinge]
    drawn: build.Drawn | None  # the device at the spec's arc tolerance; None if it was never drawn
    checks: list[Check]
    rounds: list[LoopRound]
    motion_note: str | None = None  # set when a position task is drawn at a scale other than 1
    validation: Any = None  # the validation of the drawn device, when there is one
    linkage: Any = None  # the compensated synthesis (KinematicsResult) the device is drawn from; None: the spec's
    compensation: comp_.Compensation | None = None  # the compensation run of the candidate drawn, when one ran

    @property
    def prb(self) -> PrbLinkage | None:
        """The linkage drawn, when compensation changed it (None: the synthesis's own)."""
        return None if self.linkage is None else self.linkage.prb

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)


@dataclass
class _Judged:
    """A candidate judged as far as it got."""

    scale: float
    sweep: float
    hinges: list[Hinge]
    checks: list[Check]
    reached: str
    drawn: build.Drawn | None = None
    validation: Any = None
    figures: dict[str, float] = field(default_factory=dict)
    linkage: Any = None  # the compensated KinematicsResult drawn (None: the synthesis's linkage)
    hinge_checks: list[Check] = field(default_factory=list)  # the checks judged without polygons
    compensation: comp_.Compensation | None = None  # the compensation run that drew this linkage, or tried to

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def failed(self) -> list[str]:
        return sorted({c.name + (f"[{c.location}]" if c.location else "") for c in self.checks if not c.passed})

    def scale_free(self) -> list[str]:
        return sorted({c.name for c in self.checks if not c.passed and c.name in scales.SCALE_FREE})


def _sweeps(hspec) -> tuple[float, ...]:
    if "sweep_deg" in hspec.model_fields_set:
        return (float(hspec.sweep_deg),)
    return tuple(dict.fromkeys((*SWEEPS_DEG, float(hspec.sweep_deg))))


def _hinge_figures(prb: PrbLinkage, hinges: list[Hinge]) -> dict[str, float]:
    if not hinges:
        return {}
    drift = max(h.drift_um / min(prb.links[l].length_um for l in h.beam_link) for h in hinges)
    return {"radius_um_max": max(h.beam.radius_um for h in hinges), "drift_fraction_max": drift,
            "hinge_strain_max": max(h.peak_strain_at_required for h in hinges)}


@dataclass(frozen=True)
class _Learnt:
    """What validations taught the loop about each joint's hinge."""

    strain: dict = field(default_factory=dict)  # joint -> device peak strain / pure-couple figure
    gap: dict = field(default_factory=dict)  # joint -> the clearance its pin needs (µm)

    def __bool__(self) -> bool:
        return bool(self.strain or self.gap)


class _Candidates:
    """Judging one candidate stage by stage. Hinge sizes are scale-free: kept per (sweep, adjustments)."""

    def __init__(self, prb, spec, material, process=None, hspec=None, linkage=None, shift=None):
        self.prb, self.spec, self.material = prb, spec, material
        self.process = process or spec.process
        self.hspec = hspec or spec.hinges
        self.linkage = linkage  # a compensated synthesis (KinematicsResult) whose prb this is, or None
        self.shift = shift  # its target shifts (rad, the free pairs), or None: the spec's targets
        self.compensation: comp_.Compensation | None = None  # the record of the run that chose this linkage
        self._sizes: dict = {}

    def sizes(self, sweep: float, learnt: _Learnt | None = None):
        learnt = learnt or _Learnt()
        key = (sweep, tuple(sorted(learnt.strain.items())), tuple(sorted(learnt.gap.items())))
        if key not in self._sizes:
            hs = self.hspec.model_copy(update={"sweep_deg": sweep})
            self._sizes[key] = substitute.size(self.prb, self.material, self.process, hs, self.spec.layout,
                                               learnt.strain, learnt.gap)
        return self._sizes[key]

    def cheap(self, s: float, sweep: float, learnt: _Learnt | None = None) -> _Judged:
        """Place the hinges and judge them without polygons."""
        scaled = self.prb.scaled(s)
        hinges = substitute.place(scaled, self.sizes(sweep, learnt), self.material, self.process)
        hs = self.hspec.model_copy(update={"sweep_deg": sweep})
        hc = substitute.checks(hinges, self.material, scaled, hs)
        return _Judged(s, sweep, hinges, hc, "hinges", figures=_hinge_figures(scaled, hinges), linkage=self.linkage,
                       hinge_checks=hc, compensation=self.compensation)

    def draw(self, j: _Judged, tol: float) -> _Judged:
        d = build.draw(self.prb.scaled(j.scale), j.hinges, tol, self.process.trench_um, self.process.min_line_um,
                       self.process)
        return dataclasses.replace(j, checks=j.hinge_checks + d.checks, reached="drawn", drawn=d)

    def drawn(self, s: float, sweep: float, learnt: _Learnt) -> _Judged:
        """Cheap, then drawn with coarse arcs: as far as the candidate passes (what validation needs)."""
        j = self.cheap(s, sweep, learnt)
        return self.draw(j, COARSE_TOL_UM) if j.passed else j

    def final(self, j: _Judged, tol: float) -> _Judged:
        """A candidate that passed everything, drawn at the spec's arc tolerance (the layout written) and
        judged again on those polygons; its validation kept (it depends on the hinges, not the polygons)."""
        d = self.draw(j, tol)
        v = list(j.validation.checks) if j.validation is not None else []
        return dataclasses.replace(d, checks=d.checks + v, reached=j.reached, validation=j.validation)

    def fits(self, s: float, sweep: float) -> _Judged:
        """Whether the candidate fits as first sized (no validation)."""
        return self.drawn(s, sweep, _Learnt())


Validate = Callable[[float, list[Hinge]], Any]  # (drawn scale, hinges as placed) -> Validation (with .checks)
MAX_RESIZE = 4  # rounds of re-sizing one candidate's hinges from its validation
MAX_GROWTH = 2.0  # a re-size lengthens a beam by at most this factor per round


def design(prb: PrbLinkage, spec, material, *, angles: bool, validate: Validate | None = None,
           compensation: comp_.Compensator | None = None) -> Outcome:
    """Hinges and drawing for a PRB linkage: the first candidate that passes every check, the
    smallest scale first (only the spec's, for a task of positions), each scale's hinge variants
    in turn. `validate(scale, hinges)` returns the drawn device's validation (an object with
    `.checks`); where it misses its target and a `compensation` is given (function generators),
    the linkage is re-synthesised through compensated targets (`_compensate`); where it fails on
    strain or on a closing gap, the same candidate is re-sized from what it measured (learn) before
    the loop moves on; without `validate` the loop stops at the drawn device."""
    lspec = spec.layout
    cands = _Candidates(prb, spec, material)
    rounds: list[LoopRound] = []
    sweeps = list(_sweeps(spec.hinges))
    best: _Judged | None = None
    prev: tuple[float, float] | None = None
    # learnt from validations. Strain factors carry to later candidates (the joint forces shrink as the
    # device grows, so they err on the safe side); a widened clearance is one candidate's own
    learnt = _Learnt()
    note = ""  # what the last decision changed besides scale and sweep

    def record(j: _Judged, stop: str, what: str | None = None) -> None:
        nonlocal prev, note
        note = note if what is None else what
        if prev is None:
            changed = "first candidate"
        else:
            what = [f"scale {prev[0]:g} → {j.scale:g}"] if j.scale != prev[0] else []
            what += [f"hinge sweep {prev[1]:g}° → {j.sweep:g}°"] if j.sweep != prev[1] else []
            what += [note] if note else []
            changed = ", ".join(what) or "nothing"
        prev, note = (j.scale, j.sweep), ""
        rounds.append(LoopRound(round=len(rounds) + 1, scale=j.scale, sweep_deg=j.sweep, changed=changed,
                                reached=j.reached, passed=j.passed, failed=j.failed(), figures=j.figures, stop=stop))

    def then(stop: str) -> None:  # the last round was recorded by the compensation: add what the loop did next
        rounds[-1] = rounds[-1].model_copy(update={"stop": f"{rounds[-1].stop}; then {stop}"})

    def done(j: _Judged) -> Outcome:
        return _finish(j, rounds, angles, lspec, ok=True, text=_chosen(j, lspec, angles))

    floor = 0.0  # the smallest scale the validated error asks for (angles only)
    seen: list[tuple[float, float]] = []  # (scale, the device's target error there), to learn how it falls
    for s in scales.candidates(lspec.scale, angles):
        if s < floor and s != scales.SCALES[-1]:
            continue  # the validated device says this scale is too small: not even drawn
        missed = None  # the smallest target error a candidate at this scale reached
        for sweep in list(sweeps):
            learnt = _Learnt(learnt.strain)
            cur, val, it = cands, validate, None  # the linkage drawn: the synthesis's until compensation moves it
            widened_at = None  # the smallest gap (µm) when the loop last widened a clearance
            for attempt in range(MAX_RESIZE + 1):
                j = cur.drawn(s, sweep, learnt)
                if not j.passed:
                    free = j.scale_free()
                    if free and not learnt:
                        sweeps.remove(sweep)
                        why = f"{', '.join(free)} fail at any scale: this hinge variant is dropped"
                    else:
                        why = "does not fit at this scale"
                    record(j, why)
                    if best is None or best.reached == "hinges" and j.reached != "hinges":
                        best = j
                    break
                if val is None:
                    j = cur.final(j, lspec.arc_tolerance_um)
                    record(j, "every check passes: stop" if j.passed else "fails at the spec's arc tolerance")
                    if j.passed:
                        return done(j)
                    break
                j = _validated(j, val(s, j.hinges))
                compensated = False
                if compensation is not None and _compensable(j):
                    # compliance-compensated synthesis: the device, not its linkage, through the spec's points
                    it = it or comp_.Broyden.start(compensation.problem)
                    j, cur, val = _compensate(j, cur, val, it, compensation, learnt, record, spec, material)
                    compensated = True
                elif j.passed:
                    record(j, "every check passes, the drawn device's validation too")
                # how this round's decision is recorded: the compensation recorded the round already
                end = then if compensated else functools.partial(record, j)
                if j.passed:  # the layout that would be written: drawn at the spec's arc tolerance
                    j = cur.final(j, lspec.arc_tolerance_um)
                    then("drawn at the spec's arc tolerance: stop" if j.passed else
                         "the drawing at the spec's arc tolerance fails " + ", ".join(j.failed()))
                    if j.passed:
                        return done(j)
                    break
                if best is None or best.validation is None or _worse(best, j):
                    best = j
                err, budget = _target(j.validation)
                if err is not None and budget and err > budget:
                    missed = err if missed is None else min(missed, err)
                new, what = learn(learnt, j, material)
                gap = j.validation.min_gap_um
                if new.gap != learnt.gap and widened_at is not None and gap <= widened_at:
                    # the last widening left the gap no wider: a wider clearance means a larger, softer arc
                    # whose joint moves more under the same forces; widening again would chase it
                    stop = (f"widening the clearance did not open the gap ({widened_at:.2f} → {gap:.2f} µm): "
                            "the loop moves to the next candidate")
                    end(stop)
                    break
                if new.gap != learnt.gap:
                    widened_at = gap
                if new != learnt and attempt < MAX_RESIZE:
                    stop = f"the drawn device misses its budget; its hinges re-sized from its validation: {what}"
                    end(stop)
                    learnt, note = new, what
                    if it is not None:
                        it.forget()  # re-sized hinges: another compliance, no secant pair across
                    continue
                stop = "the drawn device misses its budget: the loop moves to the next candidate"
                end(stop)
                break
        if not sweeps:
            break
        if angles and missed is not None:
            seen.append((s, missed))
            floor = needed_scale(seen, _target(best.validation)[1])
            note = f"scale raised: the validated error {missed:.3g}° asks for ≥ {floor:.3g}"
    return _failed(prb, spec, material, cands, best, rounds, angles)


def _validated(j: _Judged, v) -> _Judged:
    return dataclasses.replace(j, checks=j.checks + list(v.checks), reached="validated", validation=v,
                               figures={**j.figures, **validation_figures(v)})


def _compensable(j: _Judged) -> bool:
    """A validated device that misses its target while following its linkage through the whole range."""
    failed = {c.name for c in j.checks if not c.passed}
    return "validation-target" in failed and "validation-converged" not in failed


def _compensate(j: _Judged, cur: _Candidates, val, it: comp_.Broyden, comp: comp_.Compensator, learnt: _Learnt,
                record, spec, material):
    """Compliance-compensated synthesis at this candidate's scale and hinge variant: shift the synthesis's
    output targets by the device's error at the precision points (a secant-Newton step,
    memsyn_cli.kinematics.compensate), re-synthesise exactly (Freudenstein), re-place the hinges, redraw,
    re-validate; until the device meets its target, or the residual stops falling. Every validation is
    one round. Returns the best candidate (carrying the run's record), the candidates and validation of its
    linkage (a compensated linkage's candidates carry the record too, for the candidates re-sized from it)."""
    p, s, sweep = comp.problem, j.scale, j.sweep
    x = np.zeros(len(p.free)) if cur.shift is None else cur.shift
    chosen = (j, cur, val)

    r = _point_errors(p, cur, j)
    if r is None:
        record(j, "the device does not reach every precision configuration: nothing to compensate")
        return j, cur, val
    it.x = x
    it.observe(x, r, _target(j.validation)[0])
    err, budget = _target(j.validation)
    record(j, f"the drawn device misses its target by {err:.3g}° (budget {budget:g}°): compensation shifts the "
              "synthesis's output targets by its error")
    stop, n = "", 0
    while True:
        if it.stalled >= comp_.STALLS:
            stop = f"the residual stopped falling (best {it.best:.3g}°)"
            break
        if n >= comp_.MAX_ITERATIONS:
            stop = f"{n} iterations"
            break
        n += 1
        x_new, kin, refused = it.x, None, ""
        for h in range(comp_.HALVINGS + 1):  # a linkage the synthesis refuses: half the step, up to HALVINGS times
            x_new = it.x + (it.step() - it.x) * 0.5 ** h
            kin, refused = comp_.accepted(comp.resynth, x_new)
            if kin is not None:
                break
        if kin is None:
            stop = f"no acceptable linkage through the shifted targets, the step halved {comp_.HALVINGS} times ({refused})"
            break
        shifts = np.degrees(p.shifts(x_new))
        what = f"compensation {len(it.history)}: output targets shifted by [{', '.join(f'{v:+.3g}' for v in shifts)}]°"
        nxt = _Candidates(kin.prb, spec, material, linkage=kin, shift=x_new)
        jj = nxt.drawn(s, sweep, learnt)
        if not jj.passed:
            record(jj, "the compensated linkage's device does not fit: compensation stops", what)
            stop = "the compensated linkage's device does not fit"
            break
        vv = comp.validator(kin)
        jj = _validated(jj, vv(s, jj.hinges))
        r = _point_errors(p, nxt, jj)
        if r is None:
            record(jj, "the compensated device does not reach every precision configuration: compensation stops",
                   what)
            stop = "the compensated device does not reach every precision configuration"
            break
        it.x = x_new
        it.observe(x_new, r, _target(jj.validation)[0])
        if _worse(chosen[0], jj):
            chosen = (jj, nxt, vv)
        e, _ = _target(jj.validation)
        if jj.passed:
            record(jj, "every check passes, the drawn device's validation too", what)
            stop = "the device meets every check"
            break
        if e is not None and e <= budget:
            record(jj, "the device meets its target; other checks fail", what)
            stop = "the device meets its target"
            break
        record(jj, f"the device's residual at the precision points {it.history[-1]:.3g}° (target error {e:.3g}°)",
               what)
    jbest, cbest, vbest = chosen
    it.x = np.zeros(len(p.free)) if cbest.shift is None else cbest.shift
    rec = comp_.record(p, it, cbest.linkage, s, sweep, stop)
    if cbest.linkage is not None:
        cbest.compensation = rec
    return dataclasses.replace(jbest, compensation=rec), cbest, vbest


def _point_errors(p, cands: _Candidates, j: _Judged):
    """The device's error (rad) at the free precision configurations, or None where one is not reached."""
    r = comp_.point_errors(p, cands.prb, j.validation)[p.free]
    return None if np.any(~np.isfinite(r)) else r


def _target(v) -> tuple[float | None, float | None]:
    """The device's error against the spec's target, and its budget (angles or µm, whichever the task has)."""
    budget = getattr(v, "budget", {}) or {}
    for key in ("target_error_deg_max", "target_error_um_max", "path_error_um_max"):
        val = getattr(v, key, None)
        if val is not None and key in budget:
            return float(val), float(budget[key])
    return None, None


def needed_scale(seen: list[tuple[float, float]], budget: float) -> float:
    """The scale at which the device's error would meet the budget (with a 10 % margin). The error
    falls as a power of the scale: the joint forces fall as 1/L and the hinges' translation with them,
    against links L long. The power is measured from the last two validated scales (1 from one)."""
    (s1, e1) = seen[-1]
    p = 1.0
    if len(seen) >= 2:
        s0, e0 = seen[-2]
        if s1 > s0 and e0 > e1 > 0:
            p = min(2.0, max(0.5, math.log(e0 / e1) / math.log(s1 / s0)))
    return s1 * (1.1 * e1 / budget) ** (1 / p) if e1 > budget > 0 else s1


def learn(learnt: _Learnt, j: _Judged, material) -> tuple[_Learnt, str]:
    """Hinge sizes from a failed validation. A beam whose strain under the joint forces (axial and
    force-induced bending included) exceeds the limit is lengthened by that ratio over the
    pure-couple figure it was sized by (bending strain ~ 1/R at a given rotation), with a 2 % margin.
    A joint whose pin meets its socket gets the clearance its pin used, a quarter more and 0.5 µm:
    the pin and socket part as the hinge's rotation centre drifts, which no scale changes. (Not while
    the target is missed too: a wider clearance means a larger, softer arc, and a larger device, which
    the target asks for, may open the gap by itself.)"""
    strain, gap, what = dict(learnt.strain), dict(learnt.gap), []
    failed = {c.name for c in j.checks if not c.passed}
    by_joint = {h.joint: h for h in j.hinges}
    for hv in j.validation.hinges:
        h = by_joint.get(hv.joint)
        if h is None:
            continue
        if "validation-strain" in failed and hv.peak_strain > material.strain_limit and h.peak_strain_at_required > 0:
            old = strain.get(hv.joint, 1.0)  # still over: at least the remaining excess on top of what was learnt
            f = max(hv.peak_strain / h.peak_strain_at_required, old * hv.peak_strain / material.strain_limit) * 1.02
            f = min(f, MAX_GROWTH * old)  # a step at a time: the beam model's strain is not linear that far
            if f > old:
                strain[hv.joint] = f
                what.append(f"beam {hv.joint} sized for {f:.2f}× the pure-couple strain")
        if "validation-contact" in failed and "validation-target" not in failed and hv.min_gap_um <= 0:
            g = h.gap_um + 1.25 * -hv.min_gap_um + 0.5
            gap[hv.joint] = g
            what.append(f"joint {hv.joint} clearance {h.gap_um:.1f} → {g:.1f} µm")
    return _Learnt(strain, gap), "; ".join(what)


def validation_figures(v) -> dict[str, float]:
    """The validation's headline numbers, for the loop's record."""
    out = {}
    for key in ("target_error_deg_max", "path_error_um_max", "function_error_deg_max", "peak_strain_max",
                "input_torque_uNum_max", "input_force_uN_max", "min_gap_um"):
        val = getattr(v, key, None)
        if isinstance(val, (int, float)) and math.isfinite(val):
            out[key] = float(val)
    return out


def _worse(a: _Judged, b: _Judged) -> bool:
    """Whether validated candidate a misses its budget by more than b (fewer failed checks, then smaller error)."""
    fa, fb = len(a.failed()), len(b.failed())
    if fa != fb:
        return fa > fb
    key = lambda j: j.figures.get("target_error_deg_max", j.figures.get("path_error_um_max", math.inf))  # noqa: E731
    return key(a) > key(b)


def _chosen(j: _Judged, lspec, angles: bool) -> str:
    if lspec.scale == "auto" and angles:
        return (f"scale {j.scale:g}: the smallest standard scale at which every check passes "
                f"(hinge sweep {j.sweep:g}°)")
    if lspec.scale == "auto":
        return "scale 1: the spec's positions are drawn as given (a task of positions is never rescaled by auto)"
    return f"scale {j.scale:g}, as the spec asks"


def _finish(j: _Judged, rounds, angles, lspec, ok: bool, text: str, name: str = "scale") -> Outcome:
    checks = j.checks + [check(name, ok, text)]
    c = j.compensation
    if c is not None:
        checks.append(check("compensation", True,
                            (f"compliance-compensated synthesis: {c.iterations} iterations, the device's error at the "
                             f"precision points {c.residual_deg[0]:.3g}° → {min(c.residual_deg):.3g}°; output targets "
                             f"corrected by [{', '.join(f'{v:+.3g}' for v in c.correction_deg)}]° ({c.stop})")
                            if c.applied else f"compliance-compensated synthesis tried ({c.iterations} iterations, "
                            f"{c.stop}); the device drawn is the synthesis's own linkage"))
    return Outcome(j.scale, j.hinges, j.drawn if j.reached != "hinges" else None, checks, rounds,
                   scales.motion_note(j.scale, angles), j.validation, j.linkage, c)


def _failed(prb, spec, material, cands, best: _Judged | None, rounds, angles) -> Outcome:
    """Nothing passed: the best candidate, and a `scale` check that says what would make it fit."""
    lspec = spec.layout
    if best is None:  # every variant failed a scale-free check before any was judged
        best = cands.cheap(scales.candidates(lspec.scale, angles)[0], _sweeps(spec.hinges)[0])
    s = best.scale
    if best.validation is not None:
        text = (f"no candidate's drawn device meets its budget (best: scale {s:g}, hinge sweep {best.sweep:g}°, "
                f"failing {', '.join(best.failed())}); what limits it: {limit(prb, best, material)}")
    elif lspec.scale == "auto" and angles:
        text = f"no standard scale up to {scales.SCALES[-1]} passes"
        free = best.scale_free()
        if free:
            text = f"scale cannot help: {', '.join(free)} fail at any scale"
    else:
        text = (("positions are the user's: drawn at scale 1, the spec's positions (layout.scale: auto never "
                 "changes them)" if lspec.scale == "auto" else f"drawn at scale {s:g}, as the spec asks")
                + "; the hinges do not fit: " + _remedies(prb, spec, material, cands, s, angles, best))
    if best.reached == "hinges" or best.drawn is None:
        if best.linkage is not None:
            cands = _Candidates(best.linkage.prb, spec, material, linkage=best.linkage)
        best = cands.draw(best, lspec.arc_tolerance_um)  # the drawing shows the user what does not fit
    return _finish(best, rounds, angles, lspec, ok=False, text=text,
                   name="design-loop" if best.validation is not None else "scale")


def _remedies(prb, spec, material, cands, s: float, angles: bool, best: _Judged) -> str:
    """What would make the device fit at scale s: each tried, cheapest judgements first."""
    free = best.scale_free()
    out = []
    larger = next((c for c in scales.SCALES if c > s and any(cands.fits(c, w).passed for w in _sweeps(spec.hinges))),
                  None)
    if not free and larger is not None:
        f = larger / s
        out.append(f"scale {larger:g} passes (set layout.scale: {larger:g} or auto)" if angles else
                   f"larger poses: the spec's positions × {f:g} pass (or layout.scale: {larger:g}, which scales "
                   "the motion)")
    elif free:
        out.append(f"no scale can help: {', '.join(free)} fail at any scale")
    process = spec.process
    if process.min_trench_um is None:
        for frac in (0.8, 0.6, 0.5, 0.4, 0.3):
            shallow = process.model_copy(update={"depth_um": process.depth_um * frac})
            alt = _Candidates(prb, spec, material, process=shallow)
            if any(alt.fits(s, w).passed for w in _sweeps(spec.hinges)):
                out.append(f"a shallower etch: process.depth_um {shallow.depth_um:g} (trench {shallow.trench_um:g} µm) "
                           "fits")
                break
        else:
            out.append(f"no shallower etch down to {0.3 * process.depth_um:g} µm fits")
    w = spec.hinges.width_um
    if w is not None and w > process.min_line_um:
        thin = spec.hinges.model_copy(update={"width_um": None})
        alt = _Candidates(prb, spec, material, hspec=thin)
        ok = any(alt.fits(s, sw).passed for sw in _sweeps(spec.hinges))
        out.append(f"a thinner beam: the process's {process.min_line_um:g} µm line (hinges.width_um) "
                   + ("fits" if ok else "does not fit either"))
    else:
        out.append(f"the beam is already the process's thinnest line ({process.min_line_um:g} µm)")
    return "; ".join(out)


DEAD_POINT_DEG = 20.0  # links at a moving joint this close to collinear: the device stretches its hinges there


def collinearity_deg(prb: PrbLinkage) -> tuple[float, str]:
    """How close the links at a joint come to lying in line over the motion (0: a dead point), and where."""
    worst, where = 90.0, ""
    for j, joint in prb.joints.items():
        la, lb = joint.links
        if prb.links[la].ground or prb.links[lb].ground:
            continue
        for conf in prb.configurations + prb.motion:
            J = np.asarray(conf[j])
            vs = []
            for link in (la, lb):
                other = next((n for n in prb.nodes(link) if n != j and n in conf), None)
                if other is not None:
                    vs.append(np.asarray(conf[other]) - J)
            if len(vs) == 2 and all(np.hypot(*v) > 0 for v in vs):
                c = abs(float(vs[0] @ vs[1])) / (np.hypot(*vs[0]) * np.hypot(*vs[1]))
                a = math.degrees(math.acos(min(1.0, c)))
                if a < worst:
                    worst, where = a, j
    return worst, where


def limit(prb: PrbLinkage, j: _Judged, material) -> str:
    """What limits a validated candidate that misses its budget, in words: strain, a closing gap
    (translational compliance), a dead point, or the hinges' compliance at large."""
    v, failed = j.validation, {c.name for c in j.checks if not c.passed}
    out = []
    if "validation-converged" in failed:
        out.append("the device stops following its linkage inside the range (a snap or a locked joint)")
    if "validation-strain" in failed:
        hv = max(v.hinges, key=lambda h: h.peak_strain)
        out.append(f"strain: {hv.peak_strain:.3%} at joint {hv.joint} under the joint forces (limit "
                   f"{material.strain_limit:.2%}), after re-sizing the beams")
    if "validation-contact" in failed:
        out.append("translational compliance: the hinges translate under the joint forces until a pin meets "
                   "its socket" + (f" (joint {v.contact.joint})" if v.contact else ""))
    if "validation-target" in failed:
        a, where = collinearity_deg(prb)
        if a < DEAD_POINT_DEG:
            out.append(f"a dead point: the links at joint {where} come within {a:.1f}° of collinear in the motion, "
                       "where the device stretches its hinges instead of following the linkage")
        else:
            out.append("translational compliance: the device departs from its linkage by "
                       f"{getattr(v, 'function_error_deg_max', None) or 0:.3g}° as its hinges translate under the "
                       "joint forces")
    return "; ".join(out) or ", ".join(j.failed())
