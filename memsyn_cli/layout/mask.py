"""The mask a drawn device becomes, and its judgement on the polygons as written.

`of_device(prb, drawn, spec)`: the device's layout (memsyn_cli.layout.build.to_layout), then `judged`: framed
(memsyn_cli.layout.frame.complete: every edge out by the etch bias, the etch band, die, text, marks) and judged
there, as a fab would see it: `layout-valid` (every polygon valid on the 1 nm grid, within GDSII's range), memsyn's
DRC (memsyn_cli.layout.drc, each layer merged), on SOI the HF release of the written polygons
(memsyn_cli.layout.release), and, where an actuator is drawn, its separate nets (memsyn_cli.layout.nets).

The design loop judges every candidate's final drawing by it (memsyn_cli.design_rounds `_Candidates.final`: a
failed rule fails the candidate's pass, and the loop tries its next hinge variant and scale); the pipeline writes
the chosen candidate's mask and its checks, judged again only when an actuator is drawn on it.
"""

from __future__ import annotations

from dataclasses import dataclass

from memsyn_cli.checks import Check, check
from memsyn_cli.layout import build, drc, frame, release
from memsyn_cli.layout.model import Layout


@dataclass(frozen=True)
class Mask:
    """A device's layout, the mask written from it and the checks on that mask."""

    drawn: Layout  # the device's polygons (build.to_layout), before the frame: what an actuator is drawn on
    layout: Layout  # the mask as written (frame.complete of `drawn`)
    checks: list[Check]

    @property
    def failed(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]


def of_device(prb, drawn: build.Drawn, spec) -> Mask:
    """The mask of drawn device `drawn` (on `prb`, the linkage scaled as drawn; spec: the DesignSpec), judged."""
    return judged(build.to_layout(prb, drawn, spec.layout), spec)


def judged(lay: Layout, spec, *, nets: bool = False) -> Mask:
    """Layout `lay` framed as the mask that is written, and judged on those polygons (`nets`: the actuator's
    rotor, stators and field as separate nets, memsyn_cli.layout.nets)."""
    written = frame.complete(lay, spec, spec.name)
    valid = build.validity(written)
    checks = [valid]
    if not valid.passed:  # invalid polygons, or beyond GDSII's range: no mask to judge
        checks.append(check("drc", False, "not run: the layout is not valid (see layout-valid)"))
        return Mask(lay, written, checks)
    checks += drc.checks(drc.check_layout(written, spec.process, spec.layout.arc_tolerance_um))
    if spec.process.etch == "soi":  # the HF release on the written polygons: released parts free, anchors kept
        checks += release.written_checks(drc.layers_of_layout(written), spec.process)
    if nets:
        from memsyn_cli.layout import nets as nets_

        checks += nets_.check_nets(written, spec.process.mask_trench_um, spec.layout.arc_tolerance_um)
    return Mask(lay, written, checks)
