"""The design search's ranking and choice (docs/design-loop.md "The design search"): the screen of the linkages
before any scale, which candidates may still win at a scale (`_beyond`, `_leader`), the objective
(`objective`, `margin`), and the choice among the candidates' designs with every candidate's record (`_choose`).
A `run` here is one candidate's state through the loop (memsyn_cli.design_loop._Run)."""

from __future__ import annotations

import math

from memsyn_cli import scale as scales
from memsyn_cli.checks import check
from memsyn_cli.design_advice import _failed
from memsyn_cli.design_records import CandidateRecord, DesignChoice, LoopRound, Search, _chosen, _finish
from memsyn_cli.design_rounds import _Judged, _label, _target, die_um, linkage_span_um

OBJECTIVE_UNITS = {"area": "mm²", "torque": "µN·µm", "margin": "1"}


def _screen(runs: list) -> None:
    """Drop, before any scale, the linkages that fail a check of their own no scale mends: their links cross in the
    motion, or (when another candidate passes them) the synthesis's own checks (transmission, structural error)."""
    for run in runs:
        cross = scales.link_crossing(run.cand.prb)
        if not cross.passed:
            run.stopped, run.screened = f"its linkage fails link-crossing ({cross.detail}): dropped, never drawn", True
    clean = [r for r in runs if not r.stopped and all(c.passed for c in r.cand.checks)]
    for run in runs:
        bad = sorted({c.name for c in run.cand.checks if not c.passed})
        if clean and bad and not run.stopped:
            run.stopped = f"its linkage fails {', '.join(bad)} (no scale mends a linkage): dropped, never drawn"
            run.screened = True


def _beyond(run, s: float, dspec, leader: float | None) -> str:
    """Why candidate `run` is not drawn at scale s, or "": its die would exceed design.max_die_um, or (objective
    area) could not be smaller than the best found so far (`leader`, mm²)."""
    x, y = linkage_span_um(run.cand.prb, s)
    if run.cap is not None and s >= run.cap:  # (a jump back may name the capped scale itself: judged already)
        return f"its die at scale {run.cap:g} already exceeds design.max_die_um; a larger scale only grows it"
    if dspec.max_die_um is not None and (x > dspec.max_die_um[0] or y > dspec.max_die_um[1]):
        return (f"at scale {s:g} its joints alone span {x:.0f} × {y:.0f} µm, beyond design.max_die_um "
                f"{dspec.max_die_um[0]:g} × {dspec.max_die_um[1]:g} µm")
    if leader is not None and x * y * 1e-6 >= leader:
        return (f"at scale {s:g} its joints alone span {x:.0f} × {y:.0f} µm ({x * y * 1e-6:.3g} mm²), no smaller than "
                f"the best die found ({leader:.3g} mm²): it cannot win on area")
    return ""


def _leader(runs: list, dspec) -> float | None:
    """The smallest die area (mm²) among the designs that passed so far (objective area only)."""
    if dspec.objective != "area":
        return None
    areas = [objective(r.passed, dspec)[0] for r in runs if r.passed is not None]
    return min(areas) if areas else None


def objective(j: _Judged, dspec) -> tuple[float, float | None]:
    """(cost to minimise, the value design.json reports) of a judged design by design.objective: area, the die's
    bounding box (mm²); torque, the validated input torque (or force, for force actuation); margin, the smallest
    margin of the budgets and ceilings it is judged against (1 − value/limit; the larger the better)."""
    if dspec.objective == "area":
        die = j.die
        a = None if die is None else die[0] * die[1] * 1e-6
        return (math.inf if a is None else a), a
    if dspec.objective == "torque":
        v = j.validation
        t = None if v is None else (v.input_torque_uNum_max if v.input_torque_uNum_max is not None
                                    else v.input_force_uN_max)
        return (math.inf if t is None else float(t)), t
    m = margin(j, dspec)
    return (math.inf if m is None else -m), m


def margin(j: _Judged, dspec) -> float | None:
    """The smallest of 1 − value/limit over the validated budgets (validation.budget), the strain limit and the
    design ceilings set (die, input torque or force)."""
    v, out = j.validation, []
    if v is not None:
        out += [1 - abs(float(getattr(v, k))) / lim for k, lim in (v.budget or {}).items()
                if isinstance(getattr(v, k, None), (int, float)) and lim]
        out.append(1 - v.peak_strain_max / v.strain_limit)
        for key, lim in (("input_torque_uNum_max", dspec.max_input_torque_uNum), ("input_force_uN_max", dspec.max_input_force_uN)):
            if lim is not None and getattr(v, key, None) is not None:
                out.append(1 - getattr(v, key) / lim)
    die = j.die
    if dspec.max_die_um is not None and die is not None:
        out += [1 - die[0] / dspec.max_die_um[0], 1 - die[1] / dspec.max_die_um[1]]
    return min(out) if out else None


def _choose(runs: list, spec, material, angles: bool, rounds: list[LoopRound], remedies) -> Search:
    """The best validated design by the objective among the candidates' designs that pass; when none passes, the
    candidate that got furthest, with a failed check naming what limits it (`remedies`: design_advice's search
    for what would make it fit, as the loop passes it)."""
    dspec, lspec = spec.design, spec.layout
    passed = [r for r in runs if r.passed is not None]
    if passed:
        score = {id(r): objective(r.passed, dspec) for r in passed}  # (cost, value), once per design
        win = min(passed, key=lambda r: (score[id(r)][0], r.cand.rank))
        value = score[id(win)][1]
        why = _why_chosen(win, value, len(passed), dspec)
        out = _finish(win.passed, rounds, angles, lspec, ok=True, text=_chosen(win.passed, lspec, angles),
                      extra=[check("design-search", True, why)])
    else:
        tried = [r for r in runs if r.best is not None] or [r for r in runs if not r.screened] or runs[:1]
        win = min(tried, key=lambda r: (_progress(r.best), r.cand.rank))
        why = f"no candidate passes every check; linkage #{win.cand.rank} got furthest: {win.stopped}"
        out = _failed(win, spec, material, rounds, angles, len(runs), remedies)
        value = None
    records = [_record(r, r is win, why, dspec) for r in runs]
    choice = DesignChoice(objective=dspec.objective, objective_unit=OBJECTIVE_UNITS[dspec.objective],
                          objective_value=value, die_um=die_um(out.drawn), chosen=win.cand.rank, why=why)
    return Search(out, runs.index(win), records, choice)


def _progress(j: _Judged | None) -> tuple:
    """How far a failing design got, best first: validated (fewest failed checks, smallest error), drawn, placed."""
    if j is None:
        return (3, 0, math.inf)
    stage = {"validated": 0, "drawn": 1, "hinges": 2}[j.reached]
    err = _target(j.validation)[0] if j.validation is not None else None
    return (stage, len(j.failed()), math.inf if err is None else err)


def _why_chosen(win, value: float | None, n: int, dspec) -> str:
    what = {"area": "the smallest die", "torque": "the smallest validated input torque",
            "margin": "the largest budget margin"}[dspec.objective]
    die = win.passed.die
    return (f"linkage #{win.cand.rank} at scale {win.passed.scale:g} (hinge {_label(win.passed.variant)}): "
            + (f"{what} ({value:.4g} {OBJECTIVE_UNITS[dspec.objective]}" if value is not None else f"{what} (not measured")
            + f", die {die[0]:.0f} × {die[1]:.0f} µm) of the {n} candidate(s) that pass every check")


def _record(run, chosen: bool, why: str, dspec) -> CandidateRecord:
    j = run.passed or run.best
    keys = ("target_error_deg_max", "target_error_um_max", "input_torque_uNum_max", "input_force_uN_max",
            "peak_strain_max", "hinge_strain_max")
    figures = {k: v for k, v in (j.figures.items() if j else ()) if k in keys}
    value = objective(j, dspec)[1] if run.passed is not None else None
    if chosen:
        verdict = "chosen: " + why
    elif run.passed is not None:
        verdict = (f"passes every check at scale {j.scale:g}, but its {dspec.objective} "
                   + (f"{value:.4g} {OBJECTIVE_UNITS[dspec.objective]}" if value is not None else "(not measured)")
                   + " is not the best")
    else:
        verdict = run.stopped + (f" (its best: scale {j.scale:g}, failing {', '.join(j.failed())})"
                                 if j is not None and j.failed() else "")
    return CandidateRecord(rank=run.cand.rank, freedoms=run.cand.freedoms, measures=run.cand.measures,
                           reached=j.reached if j is not None else "linkage", scale=j.scale if j else None,
                           sweep_deg=j.sweep if j else None, hinge=_label(j.variant) if j else "",
                           joint_types={h.joint: h.type for h in j.hinges} if j else {},
                           die_um=j.die if j else None, figures=figures,
                           objective_value=value,
                           passed=run.passed is not None, rounds=run.mine, verdict=verdict)

