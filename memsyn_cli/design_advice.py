"""When no candidate passes (docs/design-loop.md "Honest failure"): the candidate that got furthest, and a failed
check that names what limits it and what the user could change, each remedy tried (memsyn_cli.design_limits holds
the pure explanations of the limit)."""

from __future__ import annotations


from memsyn_cli import scale as scales
from memsyn_cli.design_limits import advice
from memsyn_cli.design_limits import limit
from memsyn_cli.design_records import Outcome, _finish
from memsyn_cli.design_rounds import _Candidates, _Judged, _label, variants


def _failed(run, spec, material, rounds, angles, n: int, remedies=None) -> Outcome:
    """Nothing passed: the best candidate, and a failed check (`design-loop` once a device was validated, else
    `scale`) that says what limits it and what would change that."""
    lspec, prb, cands, best = spec.layout, run.cand.prb, run.cands, run.best
    extra = [scales.link_crossing(prb)]
    if best is None:  # every variant failed a scale-free check before any was judged, or the linkage was dropped
        best = cands.cheap(scales.candidates(lspec.scale, angles)[0], variants(spec.hinges)[0])
    s = best.scale
    some = f"none of the {n} candidate linkages' drawn devices meets" if n > 1 else "no candidate's drawn device meets"
    if best.validation is not None:
        text = (f"{some} the budget (best: linkage #{run.cand.rank}, scale {s:g}, hinge "
                f"{_label(best.variant)}, failing {', '.join(best.failed())}); what limits it: "
                f"{limit(prb, best, material)}; what could change it: {advice(spec, best)}")
    elif not extra[0].passed:
        text = f"scale cannot help: link-crossing fails at any scale ({run.stopped})"
    elif best.mask is not None and best.mask.failed:  # it fits; the mask written for it does not pass
        text = (f"drawn at scale {s:g}, the mask written for it fails {', '.join(best.failed())}: "
                f"{best.mask.failed[0].detail.split('; ')[0]} ({run.stopped})")
    elif "design.max_die_um" in run.stopped:
        text = (f"the die ceiling limits it: {run.stopped}; a larger design.max_die_um, or a smaller frame "
                "(mechanism), would let it be drawn")
    elif lspec.scale == "auto" and angles:
        text = f"no standard scale up to {scales.SCALES[-1]} passes ({run.stopped})"
        free = best.scale_free()
        if free:
            text = f"scale cannot help: {', '.join(free)} fail at any scale"
    else:
        text = (("positions are the user's: drawn at scale 1, the spec's positions (layout.scale: auto never "
                 "changes them)" if lspec.scale == "auto" else f"drawn at scale {s:g}, as the spec asks")
                + "; the hinges do not fit: " + (remedies or _remedies)(prb, spec, material, cands, s, angles, best))
    if best.reached == "hinges" or best.drawn is None:
        if best.linkage is not None:
            cands = _Candidates(best.linkage.prb, spec, material, linkage=best.linkage)
        best = cands.draw(best, lspec.arc_tolerance_um)  # the drawing shows the user what does not fit
    return _finish(best, rounds, angles, lspec, ok=False, text=text,
                   name="design-loop" if best.validation is not None else "scale", extra=extra)


def _remedies(prb, spec, material, cands, s: float, angles: bool, best: _Judged) -> str:
    """What would make the device fit at scale s: each tried, cheapest judgements first."""
    free = best.scale_free()
    out = []
    larger = next((c for c in scales.SCALES if c > s and any(cands.fits(c, w).passed for w in variants(spec.hinges))),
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
            if any(alt.fits(s, w).passed for w in variants(spec.hinges)):
                out.append(f"a shallower etch: process.depth_um {shallow.depth_um:g} (trench {shallow.trench_um:g} µm) "
                           "fits")
                break
        else:
            out.append(f"no shallower etch down to {0.3 * process.depth_um:g} µm fits")
    w = spec.hinges.width_um
    if w is not None and w > process.min_line_um:
        thin = spec.hinges.model_copy(update={"width_um": None})
        alt = _Candidates(prb, spec, material, hspec=thin)
        ok = any(alt.fits(s, sw).passed for sw in variants(spec.hinges))
        out.append(f"a thinner beam: the process's {process.min_line_um:g} µm line (hinges.width_um) "
                   + ("fits" if ok else "does not fit either"))
    else:
        out.append(f"the beam is already the process's thinnest line ({process.min_line_um:g} µm)")
    return "; ".join(out)

