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
from memsyn_cli.design import Design
from memsyn_cli.layout import build as layout
from memsyn_cli.layout import frame
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.design import DesignSpec
from memsyn_cli.topology import graph


def loop(spec: DesignSpec, kin, material, device=None) -> design_loop.Outcome:
    """The design loop of synthesis `kin`: with the spec's validation, each drawn device validated by
    `device` (memsyn_cli.validation.validate unless given: a bench counts its calls) against the
    synthesis it is drawn from (the spec's, or a compensated one)."""
    validate = comp = None
    if spec.validation.enabled:  # how the drawn device really moves (memsyn_cli.validation), inside the loop
        if device is None:
            from memsyn_cli.validation import validate as device

        def validator(k):  # the validation of the device drawn from synthesis k
            report = {"method": k.method, **k.report}
            return lambda s, hinges: device(k.prb, hinges, material, spec.process, report, spec, s)

        validate = validator(kin)
        comp = compensate.compensator(spec, kin, validator)  # function generators: None for other methods
    return design_loop.design(kin.prb, spec, material, angles=scale.angles_only(kin.method), validate=validate,
                              compensation=comp)


def run(spec: DesignSpec) -> Design:
    """topology -> kinematics -> the design loop (hinges, drawing, validation); every check collected, none printed."""
    topology = graph.build(spec.mechanism)
    checks = graph.checks(topology)
    kin = kinematics.synthesize(topology, spec.mechanism, spec.synthesis)
    checks += kin.checks
    design = dict(name=spec.name, spec=spec.model_dump(mode="json"), topology=topology,
                  kinematics={"method": kin.method, **kin.report}, prb=kin.prb)
    if kin.prb is not None:
        material = resolve(spec.material)
        out = loop(spec, kin, material)
        checks += out.checks
        prb = out.prb or kin.prb  # the linkage drawn: compensated synthesis changes it (design.json `compensation`)
        design.update(scale=out.scale, hinges=out.hinges, design_loop=out.rounds, validation=out.validation,
                      motion_scaled=out.motion_note is not None, scale_note=out.motion_note, prb=prb,
                      compensation=out.compensation)
        if out.drawn is not None and out.passed:  # never draw overlapping shapes, nor a device that misses its budget
            design["layout"] = layout.to_layout(prb.scaled(out.scale), out.drawn, spec.layout)
            design["layout"] = frame.complete(design["layout"], spec, spec.name)  # etch, die, text, marks
            valid = layout.validity(design["layout"])
            checks.append(valid)
            from memsyn_cli.layout import drc  # the mask as a fab's DRC sees it: merged per layer

            if not valid.passed:  # (invalid polygons, or beyond GDSII's range: no mask to judge)
                checks.append(check("drc", False, "not run: the layout is not valid (see layout-valid)"))
            else:
                checks += drc.checks(drc.check_layout(design["layout"], spec.process, spec.layout.arc_tolerance_um))
                if spec.process.etch == "soi":  # the HF release on the written polygons: released parts free, anchors kept
                    from memsyn_cli.layout import release

                    checks += release.written_checks(drc.layers_of_layout(design["layout"]), spec.process)
    return Design(**design, checks=checks)
