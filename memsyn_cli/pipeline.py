"""The Python API: run the stages in order, each a pure function of the previous results.

    from memsyn_cli.pipeline import run
    from memsyn_cli.spec.loader import load
    from memsyn_cli.spec.design import DesignSpec
    spec, _ = load("specs/platform_3dof.yaml", DesignSpec)
    design = run(spec)
"""

from __future__ import annotations

from memsyn_cli import design_loop, kinematics, scale
from memsyn_cli.design import Design
from memsyn_cli.layout import build as layout
from memsyn_cli.layout import frame
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.design import DesignSpec
from memsyn_cli.topology import graph


def run(spec: DesignSpec) -> Design:
    """topology -> kinematics -> the design loop (hinges, drawing, validation); every check collected, none printed."""
    topology = graph.build(spec.mechanism)
    checks = graph.checks(topology)
    kin = kinematics.synthesize(topology, spec.mechanism, spec.synthesis)
    checks += kin.checks
    design = dict(name=spec.name, spec=spec.model_dump(mode="json"), topology=topology,
                  kinematics={"method": kin.method, **kin.report}, prb=kin.prb)
    if kin.prb is not None:
        out = design_loop.design(kin.prb, spec, resolve(spec.material), angles=scale.angles_only(kin.method))
        checks += out.checks
        design.update(scale=out.scale, hinges=out.hinges, design_loop=out.rounds,
                      motion_scaled=out.motion_note is not None, scale_note=out.motion_note)
        if out.drawn is not None and out.passed:  # never draw overlapping shapes, nor a device that misses its budget
            design["layout"] = layout.to_layout(kin.prb.scaled(out.scale), out.drawn, spec.layout)
            design["layout"] = frame.complete(design["layout"], spec, spec.name)  # etch, die, text, marks
            checks.append(layout.validity(design["layout"]))
            if spec.validation.enabled:  # how the drawn device really moves (memsyn_cli.validation)
                from memsyn_cli.validation import validate

                v = validate(kin.prb, out.hinges, resolve(spec.material), spec.process, design["kinematics"], spec,
                             out.scale)
                design["validation"] = v
                checks += v.checks
    return Design(**design, checks=checks)
