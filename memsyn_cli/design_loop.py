"""The design search and its loop past the linkage (DESIGN.md §1; docs/design-loop.md).

    for each standard scale, smallest first (a task of angles; the spec's positions otherwise):
        for each candidate linkage still judged (the synthesis's ranked ones, best first):   `search`
            for each hinge variant (the arc's sweeps, mixed types, other hinge types):        `_at_scale`
                place the hinges on the scaled linkage   -> hinge checks (strain, range, centre, drift)
                draw the device (coarse arcs)            -> fit checks on the polygons, the die ceiling
                validate the drawn device                -> its own motion against the spec's budget
                (function generators: compensate the synthesis for the device's error, validate again;
                 strain or a closing gap: re-size the hinges from what the validation measured)
                draw it at the spec's arc tolerance      -> the polygons judged again, the modes (modal-ratio)
                frame it as the mask that is written     -> layout-valid, memsyn's DRC (the SOI release: later)
    the chosen design: the best by design.objective among each candidate's first design that passes

A candidate whose links cross (or whose linkage fails its own checks while another's pass) is dropped before
it is drawn; a hinge variant that fails a check no scale mends is dropped for every scale; when every
variant is dropped the candidate is too: nothing scale-free is ever grown. The scale is raised only after
every candidate and variant was judged at it, never past design.max_die_um, and (objective area) not for a
candidate whose joints alone would span more than the best die found. Once a validated device misses its
target, its candidate jumps to the scale the error asks for (`needed_scale`), and a pass after a jump is
refined by bisection over the standard scales skipped (`_refine`). A final drawing whose modes or mask fail
(memsyn_cli.layout.mask: the DRC's rules and where, in the round's `failed`) is not the candidate's pass: the
loop goes on to the next hinge variant and scale; the pipeline writes the chosen candidate's mask as judged here.

What the loop may change for one candidate:
- the hinge variant (`variants`): the arc's sweep when the spec does not fix it (a longer sweep fits the
  same profiles into a smaller radius, and the hinge keeps its centre better under the joint forces), the mixed
  variant (multi-beam where a joint turns little, arcs elsewhere), and every other hinge type
  memsyn_cli.hinges.substitute knows that hinges.type allows;
- the hinge sizes, from what the validation measured (`learn`): a beam strained beyond the limit by the
  joint forces is lengthened, a pin that meets its socket gets a wider clearance;
- the linkage itself (a Compensator: function generators today): compliance-compensated synthesis
  (`_compensate`, maths in memsyn_cli.kinematics.compensate) shifts the synthesis's targets by the drawn
  device's error at the precision points and re-synthesises, re-places, redraws and re-validates.
Every round is recorded (`design_loop[]`, with the candidate it judged), every candidate too (`candidates[]`:
how far it got, its figures, why it lost or was chosen), and the choice (`design`: objective, value, die).
Where nothing passes, a failed `scale` check (nothing validated) or `design-loop` check (validated, over
budget) names what limits the best candidate and what the user could change.

This module is the loop (`search`, one candidate at one scale `_at_scale`, `_compensate`, `_refine`); its parts by
concern: memsyn_cli.design_rounds (one round: variants, placing, drawing, validating, learning),
memsyn_cli.design_search (screen, objective, choice), memsyn_cli.design_records (the records),
memsyn_cli.design_advice (the failure's explanation).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field

import numpy as np

from memsyn_cli import scale as scales
from memsyn_cli.design_advice import _remedies
from memsyn_cli.design_records import (CandidateRecord, Candidate, DesignChoice, LoopRound, Outcome,  # noqa: F401
                                       Search)
from memsyn_cli.design_rounds import (MIXED_MAX_ROTATION_DEG, _Candidates, _compensable, _Judged,  # noqa: F401
                                      _label, _Learnt, _point_errors, _target, _validated, box_um, die_um, learn,
                                      linkage_span_um, mixed, needed_scale, variants)
from memsyn_cli.design_search import _beyond, _choose, _leader, _record, _screen, objective  # noqa: F401
from memsyn_cli.kinematics import compensate as comp_

# (the records, the round's pieces and the objective are re-exported: memsyn_cli.design and the tests name them here)

MAX_RESIZE = 4  # rounds of re-sizing one candidate's hinges from its validation


# validations one candidate may spend at one scale (re-sizes and compensation of every hinge variant together):
# a device this far from its budget after so many is not mended by more of the same at this size
MAX_VALIDATIONS_PER_SCALE = 10


@dataclass
class _Run:
    """One candidate linkage through the search: its state across the scales (its rounds go to the shared list)."""

    cand: Candidate
    cands: _Candidates
    variants: list[tuple]
    rounds: list[LoopRound]  # design_loop[], shared by every candidate
    # the strain factors validations taught, per assignment of hinge types to the joints (all arcs, the mixed one,
    # all multi-beam): they carry across scales and across the arcs' sweeps (err on the safe side), not into another
    # assignment, whose joints carry other forces (a joint's arc in the mixed device is not its arc among arcs)
    learnt: dict = field(default_factory=dict)
    best: _Judged | None = None  # the best judged so far, when none passed
    passed: _Judged | None = None  # its first design that passes every check (the smallest scale, first variant)
    floor: float = 0.0  # the smallest scale its validated error asks for (angles only)
    seen: list = field(default_factory=list)  # (scale, its target error there), to learn how the error falls
    cap: float | None = None  # a scale at which its die already exceeds design.max_die_um
    stopped: str = ""  # why the search stopped judging it ("": still judged)
    screened: bool = False  # dropped by the screen of its linkage, before any scale
    prev: tuple | None = None
    note: str = ""  # what the last decision changed besides scale and hinge variant
    mine: list[int] = field(default_factory=list)  # its round numbers

    @property
    def live(self) -> bool:
        return self.passed is None and not self.stopped

    def record(self, j: _Judged, stop: str, what: str | None = None) -> None:
        self.note = self.note if what is None else what
        if self.prev is None:
            changed = "first candidate" if not self.rounds else f"linkage #{self.cand.rank}: its first round"
        else:
            what = [f"scale {self.prev[0]:g} → {j.scale:g}"] if j.scale != self.prev[0] else []
            what += [f"hinge {_label(self.prev[1])} → {_label(j.variant)}"] if j.variant != self.prev[1] else []
            what += [self.note] if self.note else []
            changed = ", ".join(what) or "nothing"
        self.prev, self.note = (j.scale, j.variant), ""
        self.rounds.append(LoopRound(round=len(self.rounds) + 1, candidate=self.cand.rank, scale=j.scale,
                                     sweep_deg=j.sweep, hinge=_label(j.variant), changed=changed, reached=j.reached,
                                     passed=j.passed, failed=j.failed(), figures=j.figures, stop=stop))
        self.mine.append(len(self.rounds))

    def then(self, stop: str, j: _Judged | None = None) -> None:
        """Its last round was recorded already (by the compensation, or before its final drawing): add what the
        loop did next; given j, its final drawing, the round's verdict is j's (a mask the DRC refuses, a mode too
        near: the round did not pass, and its failed checks say where)."""
        k = self.mine[-1] - 1
        update = {"stop": f"{self.rounds[k].stop}; then {stop}"}
        if j is not None:
            update.update(passed=j.passed, failed=j.failed())
        self.rounds[k] = self.rounds[k].model_copy(update=update)

    def keep(self, j: _Judged) -> None:
        """The best candidate so far when none passes: validated beats drawn beats placed; among validated, the one
        that misses its budget by least (_worse)."""
        b = self.best
        if j.validation is not None:
            if b is None or b.validation is None or _worse(b, j):
                self.best = j
        elif b is None or b.reached == "hinges" and j.reached != "hinges":
            self.best = j


def search(cands: list[Candidate], spec, material, *, angles: bool, exhaustive: bool = False,
           n: int | None = None) -> Search:
    """The design search: the candidate linkages (best first by their linkage measures) drawn and validated, each
    at the smallest scale first, every candidate and hinge variant judged at a scale before the scale is raised
    (angles only; `_at_scale` is one candidate's loop at one scale). A candidate that fails a check no scale mends
    (a crossing, a hinge that cannot fit its rotation) is dropped, never grown; none is drawn beyond
    design.max_die_um. Each candidate's design is its first that passes; the chosen one is the best of those by
    design.objective. For `area`, a candidate whose linkage alone (its joints' span) would be larger at the next
    scale than the best die found is not drawn there (it cannot win: the die grows with the scale);
    `exhaustive=True` judges every candidate to its own first pass instead (the tests' reference). `n`: how many
    candidates that pass the screen are drawn (the first n; those screened out before them are recorded)."""
    rounds: list[LoopRound] = []
    runs = [_Run(c, _Candidates(c.prb, spec, material), variants(spec.hinges, c.prb), rounds) for c in cands]
    _screen(runs)
    if n is not None:
        live = [k for k, r in enumerate(runs) if not r.screened]
        runs = runs[: live[n - 1] + 1] if len(live) > n else runs
    for s in scales.candidates(spec.layout.scale, angles):
        for run in runs:
            if not run.live or (s < run.floor and s != scales.SCALES[-1]):
                continue
            leader = None if exhaustive else _leader(runs, spec.design)
            at = _jump_back(run, s, leader)
            run.stopped = _beyond(run, at, spec.design, leader)
            if run.stopped:
                continue
            missed = _at_scale(run, at, spec, material)
            if run.passed is None and run.cap == at and angles:
                _below_cap(run, spec, material)
            if run.passed is not None and angles:
                _refine(run, spec, material)
            if not run.variants and run.live:
                run.stopped = "every hinge variant fails a check no scale mends: dropped, never grown"
            elif angles and missed is not None and run.live:
                run.seen.append((at, missed))
                run.floor = needed_scale(run.seen, _target(run.best.validation)[1])
                run.note = f"scale raised: the validated error {missed:.3g}° asks for ≥ {run.floor:.3g}"
        if not any(run.live for run in runs):
            break
    for run in runs:
        if run.live:
            run.stopped = (f"no standard scale up to {scales.SCALES[-1]} passes" if angles and spec.layout.scale == "auto"
                           else "it does not pass at the scale the spec asks for")
    return _choose(runs, spec, material, angles, rounds, _remedies)


def _jump_back(run: _Run, s: float, leader: float | None) -> float:
    """The scale to judge candidate `run` at instead of s: where its validated error made it jump to s but its
    joints alone at s would span more than the best die found (`leader`, mm²), the largest standard scale it
    skipped that could still win (its pass there would be refined down like any other); else s."""
    if leader is None or not run.seen or math.prod(linkage_span_um(run.cand.prb, s)) * 1e-6 < leader:
        return s
    lo = max(x for x, _ in run.seen)
    skipped = [m for m in scales.SCALES if lo < m < s and math.prod(linkage_span_um(run.cand.prb, m)) * 1e-6 < leader]
    if skipped:
        run.note = f"scale {skipped[-1]:g}, not {s:g}: the largest it skipped whose die could still be the smallest"
    return skipped[-1] if skipped else s


def _refine(run: _Run, spec, material) -> None:
    """A candidate that passed at a scale the validated error jumped to: the standard scales it skipped between
    its last validated miss and that scale, bisected (the error falls with the scale), so that its design is at
    the smallest scale that passes, not at the jump's conservative estimate."""
    below = [s for s, _ in run.seen]
    if not below:
        return
    between = [s for s in scales.SCALES if max(below) < s < run.passed.scale]
    kept = list(run.variants)  # a probe below the pass judges the variants there; it does not rewrite the run's list
    while between:
        m = between[len(between) // 2]
        won, run.passed = run.passed, None
        run.note = f"scale refined: between the validated miss at {max(below):g} and the pass at {won.scale:g}"
        _at_scale(run, m, spec, material)
        if run.passed is not None:
            between = [s for s in between if s < m]
        else:
            run.passed, between = won, [s for s in between if s > m]
    run.variants = kept


def _below_cap(run: _Run, spec, material) -> None:
    """A candidate whose validated error made it jump to a scale where its die exceeds design.max_die_um: the
    standard scales it skipped (between its last validated miss and that scale), largest first, until one passes
    (the jump's estimate is conservative; a die at the ceiling does not say the scales under it fail:
    function_log10's linkage #6 jumped from 2.5 to 6, over the ceiling there, and passes at 5)."""
    if not run.seen:
        return
    lo = max(s for s, _ in run.seen)
    for m in reversed([s for s in scales.SCALES if lo < s < run.cap]):
        run.note = f"scale {m:g}: below the ceiling its jump to {run.cap:g} met, a scale it skipped"
        _at_scale(run, m, spec, material)
        if run.passed is not None or not run.variants:
            return


def _at_scale(run: _Run, s: float, spec, material) -> float | None:
    """One candidate at one drawn scale: each hinge variant in turn; where its drawn device misses its budget,
    compensated (function generators) and re-sized from its validation (learn) before the next variant.
    `run.passed` is set by the first design that passes every check. Returns the smallest target error a
    validated device missed by here (None: none was validated, or one passed)."""
    lspec, missed = spec.layout, None
    for variant in list(run.variants):
        types = tuple(sorted(run.cands.joint_types(variant).items()))
        learnt = _Learnt(run.learnt.get(types, {}))
        cur, val, it = run.cands, run.cand.validate, None  # the linkage drawn: the synthesis's until compensation moves it
        widened_at = None  # the smallest gap (µm) when the loop last widened a clearance
        for attempt in range(MAX_RESIZE + 1):
            if sum(run.rounds[k - 1].scale == s and run.rounds[k - 1].reached == "validated"
                   for k in run.mine) >= MAX_VALIDATIONS_PER_SCALE:
                run.then(f"{MAX_VALIDATIONS_PER_SCALE} validations spent at scale {s:g}: the loop moves on")
                break
            j = cur.drawn(s, variant, learnt)
            if not j.passed:
                free = j.scale_free()
                if free and not learnt:
                    run.variants.remove(variant)
                    why = f"{', '.join(free)} fail at any scale: this hinge variant is dropped"
                elif "design-max-die" in {c.name for c in j.checks if not c.passed}:
                    run.cap = s
                    why = "its die exceeds design.max_die_um: a larger scale only grows it"
                else:
                    why = "does not fit at this scale"
                run.record(j, why)
                run.keep(j)
                break
            if val is None:
                j = cur.final(j, lspec.arc_tolerance_um)
                run.record(j, "every check passes: stop" if j.passed else _why_final(j))
                if j.passed:
                    run.passed = j
                    return None
                run.keep(j)  # failing only what the final drawing judged (its mask): a best to report
                break
            j = _validated(j, val(s, j.hinges), spec.design)
            compensated = False
            if run.cand.compensation is not None and _compensable(j):
                # compliance-compensated synthesis: the device, not its linkage, through the spec's points
                it = it or comp_.Broyden.start(run.cand.compensation.problem)
                j, cur, val = _compensate(j, cur, val, it, run.cand.compensation, learnt, run.record, spec, material)
                compensated = True
            elif j.passed:
                run.record(j, "every check passes, the drawn device's validation too")
            # how this round's decision is recorded: the compensation recorded the round already
            end = run.then if compensated else functools.partial(run.record, j)
            if j.passed:  # the layout that would be written: drawn at the spec's arc tolerance
                j = cur.final(j, lspec.arc_tolerance_um)
                run.then("drawn at the spec's arc tolerance: stop" if j.passed else _why_final(j), j)
                if j.passed:
                    run.passed = j
                    return None
                run.keep(j)  # validated, failing only what the final drawing judged (modes, mask): a best to report
                break
            run.keep(j)
            err, budget = _target(j.validation)
            if err is not None and budget and err > budget:
                missed = err if missed is None else min(missed, err)
            new, what = learn(learnt, j, material)
            gap = j.validation.min_gap_um
            if new.gap != learnt.gap and widened_at is not None and gap <= widened_at:
                # the last widening left the gap no wider: a wider clearance means a larger, softer arc
                # whose joint moves more under the same forces; widening again would chase it
                end(f"widening the clearance did not open the gap ({widened_at:.2f} → {gap:.2f} µm): "
                    "the loop moves to the next candidate")
                break
            if new.gap != learnt.gap:
                widened_at = gap
            if new != learnt and attempt < MAX_RESIZE:
                end(f"the drawn device misses its budget; its hinges re-sized from its validation: {what}")
                learnt, run.note = new, what
                if it is not None:
                    it.forget()  # re-sized hinges: another compliance, no secant pair across
                continue
            end("the drawn device misses its budget: the loop moves to the next candidate")
            break
        run.learnt[types] = learnt.strain
    return missed


def _why_final(j: _Judged) -> str:
    """Why a candidate's final drawing is not its pass (its round's `stop`): its polygons at the spec's arc
    tolerance, its modes, or the mask written from it (the DRC; _Candidates.masked)."""
    mask = j.mask is not None and j.mask.failed
    what = "the mask written from it" if mask else "the device drawn at the spec's arc tolerance"
    return f"{what} fails {', '.join(j.failed())}: the loop goes on to the next hinge variant or scale"


def _compensate(j: _Judged, cur: _Candidates, val, it: comp_.Broyden, comp: comp_.Compensator, learnt: _Learnt,
                record, spec, material):
    """Compliance-compensated synthesis at this candidate's scale and hinge variant: shift the synthesis's
    output targets by the device's error at the precision points (a secant-Newton step,
    memsyn_cli.kinematics.compensate), re-synthesise exactly (Freudenstein), re-place the hinges, redraw,
    re-validate; until the device meets its target, or the residual stops falling. Every validation is
    one round. Returns the best candidate (carrying the run's record), the candidates and validation of its
    linkage (a compensated linkage's candidates carry the record too, for the candidates re-sized from it)."""
    p, s, sweep, variant = comp.problem, j.scale, j.sweep, j.variant
    x = np.zeros(len(p.free)) if cur.shift is None else cur.shift
    chosen = (j, cur, val)

    r = _point_errors(p, cur, j)
    if r is None:
        record(j, "the device does not reach every precision configuration: nothing to compensate")
        return j, cur, val
    it.x = x
    it.observe(x, r, _target(j.validation)[0])
    err, budget = _target(j.validation)
    unit = "°" if err == getattr(j.validation, "target_error_deg_max", None) else " µm"
    record(j, f"the drawn device misses its target by {err:.3g}{unit} (budget {budget:g}{unit}): compensation shifts the "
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
        what = f"compensation {len(it.history)}: {p.describe(x_new)}"
        nxt = _Candidates(kin.prb, spec, material, linkage=kin, shift=x_new)
        jj = nxt.drawn(s, variant, learnt)
        if not jj.passed:
            record(jj, "the compensated linkage's device does not fit: compensation stops", what)
            stop = "the compensated linkage's device does not fit"
            break
        vv = comp.validator(kin)
        jj = _validated(jj, vv(s, jj.hinges), spec.design)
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
        record(jj, f"the device's residual at the precision points {it.history[-1]:.3g} (target error {e:.3g}{unit})",
               what)
    jbest, cbest, vbest = chosen
    it.x = np.zeros(len(p.free)) if cbest.shift is None else cbest.shift
    rec = comp_.record(p, it, cbest.linkage, s, sweep, stop).model_copy(update={"hinge": _label(variant)})
    if cbest.linkage is not None:
        cbest.compensation = rec
    return dataclasses.replace(jbest, compensation=rec), cbest, vbest


def _worse(a: _Judged, b: _Judged) -> bool:
    """Whether validated candidate a misses its budget by more than b (fewer failed checks, then smaller error)."""
    fa, fb = len(a.failed()), len(b.failed())
    if fa != fb:
        return fa > fb
    def key(j):  # the error over its budget (a compensated device departs from its linkage on purpose)
        e, lim = _target(j.validation) if j.validation is not None else (None, None)
        return e / lim if e is not None and lim else math.inf

    return key(a) > key(b)

