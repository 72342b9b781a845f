"""The design loop past the linkage (DESIGN.md §1): one readable iteration from a PRB linkage to a device.

    for each candidate (drawn scale, hinge variant), cheapest judgement first:
        place the hinges on the scaled linkage   -> hinge checks (strain, range, centre, drift: no polygons)
        draw the device (coarse arcs)            -> fit checks on the polygons (bodies, trenches, collisions)
        draw it at the spec's arc tolerance      -> the layout that would be written
        validate the drawn device                -> the device's own motion against the spec's budget
        stop at the first candidate that passes; otherwise change what the loop may change and go round

What the loop may change:
- the drawn scale, for a task of angles only (memsyn_cli.scale: positions are the user's). Once a
  validated device misses its target, the loop jumps to the scale the error asks for (the error
  falls as a power of the scale, measured from the validated rounds) instead of trying every one;
- the hinge variant: the arc's sweep, when the spec does not fix it. A longer sweep fits the
  same profiles into a smaller radius, and the hinge keeps its centre better under the joint
  forces: its translational stiffness grows against its rotational one (docs/design-loop.md);
- the hinge sizes, from what the validation measured (`learn`): a beam strained beyond the limit
  by the joint forces is lengthened, a pin that meets its socket gets a wider clearance.
Every round is recorded (`design_loop[]` in design.json): what changed, its figures, how far it
got and why it went on or stopped. Where nothing passes at the size asked for, a failed `scale`
check says what would make it fit (larger poses by a factor, a shallower etch, a thinner beam);
where no drawn device meets its budget, a failed `design-loop` check names what limits it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Literal

from pydantic import Field

from memsyn_cli import scale as scales
from memsyn_cli.checks import Check, check
from memsyn_cli.hinges import substitute
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.layout import build
from memsyn_cli.prb import PrbLinkage
from memsyn_cli.spec.base import Strict

SWEEPS_DEG = (180.0, 220.0)  # hinge variants the loop may try when the spec leaves hinges.sweep_deg alone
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
    return tuple(dict.fromkeys((float(hspec.sweep_deg), *SWEEPS_DEG)))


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

    def __init__(self, prb, spec, material, process=None, hspec=None):
        self.prb, self.spec, self.material = prb, spec, material
        self.process = process or spec.process
        self.hspec = hspec or spec.hinges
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
        return _Judged(s, sweep, hinges, substitute.checks(hinges, self.material, scaled, hs), "hinges",
                       figures=_hinge_figures(scaled, hinges))

    def draw(self, j: _Judged, tol: float) -> _Judged:
        d = build.draw(self.prb.scaled(j.scale), j.hinges, tol, self.process.trench_um, self.process.min_line_um,
                       self.process)
        checks = [c for c in j.checks] + d.checks
        return _Judged(j.scale, j.sweep, j.hinges, checks, "drawn", d, figures=j.figures)

    def fits(self, s: float, sweep: float) -> _Judged:
        """Cheap, then drawn with coarse arcs: whether the candidate fits (no validation)."""
        j = self.cheap(s, sweep)
        return self.draw(j, COARSE_TOL_UM) if j.passed else j


Validate = Callable[[float, list[Hinge]], Any]  # (drawn scale, hinges as placed) -> Validation (with .checks)
MAX_RESIZE = 4  # rounds of re-sizing one candidate's hinges from its validation
MAX_GROWTH = 2.0  # a re-size lengthens a beam by at most this factor per round


def design(prb: PrbLinkage, spec, material, *, angles: bool, validate: Validate | None = None) -> Outcome:
    """Hinges and drawing for a PRB linkage: the first candidate that passes every check, the
    smallest scale first (only the spec's, for a task of positions), each scale's hinge variants
    in turn. `validate(scale, hinges)` returns the drawn device's validation (an object with
    `.checks`); where it fails on strain or on a closing gap, the same candidate is re-sized from
    what it measured (learn) before the loop moves on; without it the loop stops at the drawn device."""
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

    def record(j: _Judged, stop: str) -> None:
        nonlocal prev, note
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

    floor = 0.0  # the smallest scale the validated error asks for (angles only)
    seen: list[tuple[float, float]] = []  # (scale, the device's target error there), to learn how it falls
    for s in scales.candidates(lspec.scale, angles):
        if s < floor and s != scales.SCALES[-1]:
            continue  # the validated device says this scale is too small: not even drawn
        missed = None  # the smallest target error a candidate at this scale reached
        for sweep in list(sweeps):
            learnt = _Learnt(learnt.strain)
            for attempt in range(MAX_RESIZE + 1):
                j = cands.cheap(s, sweep, learnt)
                if j.passed:
                    j = cands.draw(j, COARSE_TOL_UM)
                    if j.passed:
                        j = cands.draw(j, lspec.arc_tolerance_um)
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
                if validate is None:
                    record(j, "every check passes: stop")
                    return _finish(j, rounds, angles, lspec, ok=True, text=_chosen(j, lspec, angles))
                v = validate(s, j.hinges)
                j = _Judged(j.scale, j.sweep, j.hinges, j.checks + list(v.checks), "validated", j.drawn, v,
                            {**j.figures, **validation_figures(v)})
                if j.passed:
                    record(j, "every check passes, the drawn device's validation too: stop")
                    return _finish(j, rounds, angles, lspec, ok=True, text=_chosen(j, lspec, angles))
                if best is None or best.validation is None or _worse(best, j):
                    best = j
                err, budget = _target(v)
                if err is not None and budget and err > budget:
                    missed = err if missed is None else min(missed, err)
                new, what = learn(learnt, j, material)
                if new != learnt and attempt < MAX_RESIZE:
                    record(j, f"the drawn device misses its budget; its hinges re-sized from its validation: {what}")
                    learnt, note = new, what
                    continue
                record(j, "the drawn device misses its budget: the loop moves to the next candidate")
                break
        if not sweeps:
            break
        if angles and missed is not None:
            seen.append((s, missed))
            floor = needed_scale(seen, _target(best.validation)[1])
            note = f"scale raised: the validated error {missed:.3g}° asks for ≥ {floor:.3g}"
    return _failed(prb, spec, material, cands, best, rounds, angles)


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
                "input_torque_uNum_max", "input_force_uN_max"):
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
    return Outcome(j.scale, j.hinges, j.drawn if j.reached != "hinges" else None, checks, rounds,
                   scales.motion_note(j.scale, angles), j.validation)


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
    import numpy as np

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
