"""The design loop past the linkage (DESIGN.md §1): one readable iteration from a PRB linkage to a device.

    for each candidate (drawn scale, hinge variant), cheapest judgement first:
        place the hinges on the scaled linkage   -> hinge checks (strain, range, centre, drift: no polygons)
        draw the device (coarse arcs)            -> fit checks on the polygons (bodies, trenches, collisions)
        draw it at the spec's arc tolerance      -> the layout that would be written
        validate the drawn device                -> the device's own motion against the spec's budget
        stop at the first candidate that passes; otherwise change what the loop may change and go round

What the loop may change:
- the drawn scale, for a task of angles only (memsyn_cli.scale: positions are the user's);
- the hinge variant: the arc's sweep, when the spec does not fix it. A longer sweep fits the
  same profiles into a smaller radius, and the hinge keeps its centre better under the joint
  forces: its translational stiffness grows against its rotational one (docs/design-loop.md).
Every round is recorded (`design_loop[]` in design.json): what changed, its figures, how far it
got and why it stopped there. Where nothing passes at the size asked for, a failed `scale` check
says what would make it fit (larger poses by a factor, a shallower etch, a thinner beam).
"""

from __future__ import annotations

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


class _Candidates:
    """Judging one (scale, sweep) candidate stage by stage; hinge sizes are scale-free, so kept per sweep."""

    def __init__(self, prb, spec, material, process=None, hspec=None):
        self.prb, self.spec, self.material = prb, spec, material
        self.process = process or spec.process
        self.hspec = hspec or spec.hinges
        self._sizes: dict[float, dict] = {}

    def sizes(self, sweep: float):
        if sweep not in self._sizes:
            hs = self.hspec.model_copy(update={"sweep_deg": sweep})
            self._sizes[sweep] = substitute.size(self.prb, self.material, self.process, hs, self.spec.layout)
        return self._sizes[sweep]

    def cheap(self, s: float, sweep: float) -> _Judged:
        """Place the hinges and judge them without polygons."""
        scaled = self.prb.scaled(s)
        hinges = substitute.place(scaled, self.sizes(sweep), self.material, self.process)
        hs = self.hspec.model_copy(update={"sweep_deg": sweep})
        return _Judged(s, sweep, hinges, substitute.checks(hinges, self.material, scaled, hs), "hinges",
                       figures=_hinge_figures(scaled, hinges))

    def draw(self, j: _Judged, tol: float) -> _Judged:
        d = build.draw(self.prb.scaled(j.scale), j.hinges, tol, self.process.trench_um, self.process.min_line_um)
        checks = [c for c in j.checks] + d.checks
        return _Judged(j.scale, j.sweep, j.hinges, checks, "drawn", d, figures=j.figures)

    def fits(self, s: float, sweep: float) -> _Judged:
        """Cheap, then drawn with coarse arcs: whether the candidate fits (no validation)."""
        j = self.cheap(s, sweep)
        return self.draw(j, COARSE_TOL_UM) if j.passed else j


Validate = Callable[[PrbLinkage, list[Hinge], build.Drawn], Any]


def design(prb: PrbLinkage, spec, material, *, angles: bool, validate: Validate | None = None) -> Outcome:
    """Hinges and drawing for a PRB linkage: the first candidate that passes every check, the
    smallest scale first (only the spec's, for a task of positions), each scale's hinge variants
    in turn. `validate(scaled_prb, hinges, drawn)` returns the drawn device's validation (an object
    with `.checks`); without it the loop stops at the drawn device."""
    lspec = spec.layout
    cands = _Candidates(prb, spec, material)
    rounds: list[LoopRound] = []
    sweeps = list(_sweeps(spec.hinges))
    best: _Judged | None = None
    prev: tuple[float, float] | None = None

    def record(j: _Judged, stop: str) -> None:
        nonlocal prev
        if prev is None:
            changed = "first candidate"
        else:
            what = [f"scale {prev[0]:g} → {j.scale:g}"] if j.scale != prev[0] else []
            what += [f"hinge sweep {prev[1]:g}° → {j.sweep:g}°"] if j.sweep != prev[1] else []
            changed = ", ".join(what) or "nothing"
        prev = (j.scale, j.sweep)
        rounds.append(LoopRound(round=len(rounds) + 1, scale=j.scale, sweep_deg=j.sweep, changed=changed,
                                reached=j.reached, passed=j.passed, failed=j.failed(), figures=j.figures, stop=stop))

    for s in scales.candidates(lspec.scale, angles):
        for sweep in list(sweeps):
            j = cands.cheap(s, sweep)
            if j.passed:
                j = cands.draw(j, COARSE_TOL_UM)
                if j.passed:
                    j = cands.draw(j, lspec.arc_tolerance_um)
            if not j.passed:
                free = j.scale_free()
                if free:
                    sweeps.remove(sweep)
                    why = f"{', '.join(free)} fail at any scale: this hinge variant is dropped"
                else:
                    why = "does not fit at this scale"
                record(j, why)
                if best is None or best.reached == "hinges" and j.reached != "hinges":
                    best = j
                continue
            if validate is not None:
                v = validate(prb.scaled(s), j.hinges, j.drawn)
                j = _Judged(j.scale, j.sweep, j.hinges, j.checks + list(v.checks), "validated", j.drawn, v,
                            {**j.figures, **validation_figures(v)})
                if not j.passed:
                    record(j, "the drawn device misses its budget: the loop changes the design")
                    if best is None or best.validation is None or _worse(best, j):
                        best = j
                    continue
            record(j, "every check passes: stop")
            return _finish(j, rounds, angles, lspec, ok=True, text=_chosen(j, lspec, angles))
        if not sweeps:
            break
    return _failed(prb, spec, material, cands, best, rounds, angles)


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


def _finish(j: _Judged, rounds, angles, lspec, ok: bool, text: str) -> Outcome:
    checks = j.checks + [check("scale", ok, text)]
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
                f"failing {', '.join(best.failed())})")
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
    return _finish(best, rounds, angles, lspec, ok=False, text=text)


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
