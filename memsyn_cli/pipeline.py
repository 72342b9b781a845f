"""The Python API: run the stages in order, each a pure function of the previous results.

    from memsyn_cli.pipeline import run
    from memsyn_cli.spec.loader import load
    from memsyn_cli.spec.design import DesignSpec
    spec, _ = load("specs/platform_3dof.yaml", DesignSpec)
    design = run(spec)
"""

from __future__ import annotations

from memsyn_cli import design_loop, kinematics, scale
from memsyn_cli.checks import check
from memsyn_cli.kinematics import compensate
from memsyn_cli.design import Design, DrawnLinkage
from memsyn_cli.layout import mask
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.design import DesignSpec
from memsyn_cli.topology import graph


def loop(spec: DesignSpec, kin, material, device=None) -> design_loop.Outcome:
    """The design loop of synthesis `kin` alone: with the spec's validation, each drawn device validated by
    `device` (memsyn_cli.validation.validate unless given: a bench counts its calls) against the
    synthesis it is drawn from (the spec's, or a compensated one)."""
    return design_loop.search([candidate(spec, kin, material, device)], spec, material,
                              angles=scale.angles_only(kin.method)).outcome


def candidate(spec: DesignSpec, kin, material, device=None, rank: int = 1) -> design_loop.Candidate:
    """Synthesis `kin` as a candidate of the design search: its linkage, the validation of a device drawn from it
    (or from a compensated synthesis of it) and its own compensator (function generators)."""
    validate = comp = None
    if spec.validation.enabled:  # how the drawn device really moves (memsyn_cli.validation), inside the loop
        if device is None:
            from memsyn_cli.validation import validate as device

        def validator(k):  # the validation of the device drawn from synthesis k
            report = {"method": k.method, **k.report}
            return lambda s, hinges: device(k.prb, hinges, material, spec.process, report, spec, s)

        validate = validator(kin)
        comp = compensate.compensator(spec, kin, validator)  # function generators: None for other methods
    c = kin.report.get("candidate") or {}
    return design_loop.Candidate(kin.prb, validate, comp, rank=c.get("rank", rank), freedoms=c.get("freedoms", {}),
                                 measures=c.get("measures", {}), checks=tuple(kin.checks))


def search(spec: DesignSpec, kins: list, material, device=None, exhaustive: bool = False) -> design_loop.Search:
    """The design search over the synthesis's ranked linkages: the best `design.candidates` of those its screen
    keeps (a linkage whose links cross is dropped before it is drawn) are drawn and validated."""
    cands = [candidate(spec, k, material, device, i + 1) for i, k in enumerate(kins)]
    return design_loop.search(cands, spec, material, angles=scale.angles_only(kins[0].method), exhaustive=exhaustive,
                              n=spec.design.candidates)


def run(spec: DesignSpec, device=None) -> Design:
    """topology -> kinematics (the ranked candidate linkages) -> the design search (hinges, drawing, validation of
    the best few, memsyn_cli.design_loop); every check collected, none printed. `device`: the validation
    (memsyn_cli.validation.validate unless given: a bench counts its calls)."""
    topology = graph.build(spec.mechanism)
    checks = graph.checks(topology)
    kins = kinematics.candidates(topology, spec.mechanism, spec.synthesis,
                                 range_margin=spec.validation.range_margin or spec.hinges.range_margin)
    kin, found = kins[0], None
    if kin.prb is not None:
        material = resolve(spec.material)
        found = search(spec, kins, material, device)
        kin = kins[found.index]
    checks += kin.checks
    design = dict(name=spec.name, spec=spec.model_dump(mode="json"), topology=topology,
                  kinematics={"method": kin.method, **kin.report}, prb=kin.prb)
    if found is not None:
        out = found.outcome
        checks += out.checks
        # the linkage drawn: compensated synthesis changes it; `prb` stays the synthesis (seed Table 2), the drawn
        # one is `prb_drawn` with the compensation's why (design.json `compensation` holds the run)
        prb = out.prb or kin.prb
        design.update(scale=out.scale, hinges=[h.masked(spec.process) for h in out.hinges], design_loop=out.rounds, validation=out.validation,
                      motion_scaled=out.motion_note is not None, scale_note=out.motion_note,
                      prb_drawn=None if out.prb is None else DrawnLinkage.of(out.prb, out.compensation),
                      compensation=out.compensation, candidates=found.records, design=found.choice)
        drawn = out.drawn is not None and out.passed  # never draw overlapping shapes, nor a device that misses its budget
        # the mask the loop built and judged for the chosen device (memsyn_cli.layout.mask; built here if it did not)
        written = (out.mask or mask.of_device(prb.scaled(out.scale), out.drawn, spec)) if drawn else None
        if drawn:
            design["layout"] = written.drawn
        if out.validation is not None and out.drawn is not None and spec.validation.modal:
            from memsyn_cli.validation import modal  # the drawn device's modes about its rest state

            design["modal"] = modal.of_device(prb.scaled(out.scale), out.hinges, out.drawn.bodies, spec, material)
            checks = [c for c in checks if c.name != "modal-ratio"] + [modal.mode_check(  # the loop's own, replaced
                design["modal"], spec.validation.min_mode_ratio, spec.validation.judge_out_of_plane_modes)]
        if out.validation is not None and out.drawn is not None:  # links and out of plane on the drawn bodies (issue 20)
            from memsyn_cli.validation import margins

            design["validation"], more = margins.of_device(out.validation, prb.scaled(out.scale), out.hinges,
                                                           out.drawn.bodies, spec, material)
            checks += more
        if spec.actuator.kind != "none" and out.validation is not None:  # sized from the validated load
            from memsyn_cli import actuator  # a rotary or linear comb drawn beside the linkage

            act = actuator.attach(spec.actuator, spec, material, prb.scaled(out.scale), out.hinges, out.validation,
                                  design.get("layout"))
            design["actuator"] = act.record
            design["layout"] = act.layout if drawn else None
            checks += act.checks
        elif spec.actuator.kind != "none":
            checks.append(check("actuator-load", False, "the actuator is sized from the validated input load: no "
                                "validated device to size it for (validation.enabled is false, or nothing was drawn)"))
        if drawn:
            die = die_of(design["layout"])  # the written silicon's own bounding box (actuator included; 1 nm grid)
            area = {"objective_value": die[0] * die[1] * 1e-6} if found.choice.objective == "area" else {}
            design["design"] = found.choice.model_copy(update={"die_um": die, **area})
            if design.get("actuator") is not None:  # the comb is on the mask: framed and judged again, its nets too
                written = mask.judged(design["layout"], spec, nets=True)
            else:  # the loop's: on SOI the release of the written polygons is judged here, not in the loop
                written = mask.released(written, spec)
            design["layout"] = written.layout  # etch, die, text, marks (frame.complete)
            checks += written.checks  # layout-valid, the DRC as a fab's sees it (merged per layer), the SOI release
    return Design(**design, checks=checks)


def die_of(lay) -> tuple[float, float] | None:
    """The bounding box [x, y] (µm) of a layout's device and anchor layers: the silicon the design draws, by the
    search's one measure (design_loop.box_um), on the written polygons (the actuator included, on the 1 nm grid)."""
    return design_loop.box_um(b for name in ("device", "anchor")
                              if name in lay.layers and (b := lay.layers[name].bounds()) is not None)
