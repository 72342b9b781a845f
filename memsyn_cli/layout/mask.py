"""The mask a drawn device becomes, and its judgement on the polygons as written.

`of_device(prb, drawn, spec)`: the device's layout (memsyn_cli.layout.build.to_layout), then `judged`: framed
(memsyn_cli.layout.frame.complete: every edge out by the etch bias, the etch band, die, text, marks) and judged
there, as a fab would see it: `layout-valid` (every polygon valid on the 1 nm grid, within GDSII's range), memsyn's
DRC (memsyn_cli.layout.drc, each layer merged), on SOI the HF release of the written polygons
(memsyn_cli.layout.release; `released` adds it to a mask judged without it), and, where an actuator is drawn, its
separate nets (memsyn_cli.layout.nets).

The design loop judges every candidate's final drawing by it, the release aside (memsyn_cli.design_rounds
`_Candidates.masked`: a failed rule fails the candidate's pass, and the loop tries its next hinge variant and
scale); the pipeline writes the chosen candidate's mask and its checks, adds the release on SOI, and judges the
mask again only when an actuator is drawn on it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from memsyn_cli.checks import Check, check
from memsyn_cli.layout import build, drc, frame, release as releases
from memsyn_cli.layout.model import Layout


@dataclass(frozen=True)
class Mask:
    """A device's layout, the mask written from it and the checks on that mask."""

    drawn: Layout  # the device's polygons (build.to_layout), before the frame: what an actuator is drawn on
    layout: Layout  # the mask as written (frame.complete of `drawn`)
    checks: list[Check]
    release_judged: bool = True  # the checks hold the SOI release (or it needs none: not SOI, no valid mask)
    silicon: list | None = None  # the merged device + anchor bodies the DRC judged (drc.Report.silicon): the release's

    @property
    def failed(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]

    @property
    def valid(self) -> bool:
        return self.checks[0].passed  # layout-valid: judged first, and nothing else without it


def of_device(prb, drawn: build.Drawn, spec, *, release: bool = True) -> Mask:
    """The mask of drawn device `drawn` (on `prb`, the linkage scaled as drawn; spec: the DesignSpec), judged."""
    return judged(build.to_layout(prb, drawn, spec.layout), spec, release=release)


def judged(lay: Layout, spec, *, release: bool = True, nets: bool = False) -> Mask:
    """Layout `lay` framed as the mask that is written, and judged on those polygons (`release`: on SOI, the HF
    release too; `nets`: the actuator's rotor, stators and field as separate nets, memsyn_cli.layout.nets)."""
    written = frame.complete(lay, spec, spec.name)
    valid = build.validity(written)
    checks = [valid]
    if not valid.passed:  # invalid polygons, or beyond GDSII's range: no mask to judge
        checks.append(check("drc", False, "not run: the layout is not valid (see layout-valid)"))
        return Mask(lay, written, checks)
    report = drc.check_layout(written, spec.process, spec.layout.arc_tolerance_um)
    m = Mask(lay, written, checks + drc.checks(report), release_judged=False, silicon=report.silicon)
    m = released(m, spec) if release else m
    if nets:
        from memsyn_cli.layout import nets as nets_

        more = nets_.check_nets(written, spec.process.mask_trench_um, spec.layout.arc_tolerance_um)
        m = dataclasses.replace(m, checks=m.checks + more)
    return m


def released(m: Mask, spec) -> Mask:
    """Mask m with the HF release judged on its written polygons, on SOI (released parts free, anchors kept),
    unless it holds it already or is not valid."""
    if m.release_judged or spec.process.etch != "soi" or not m.valid:
        return dataclasses.replace(m, release_judged=True)
    more = releases.written_checks(drc.layers_of_layout(m.layout), spec.process, m.silicon)
    return dataclasses.replace(m, checks=m.checks + more, release_judged=True)
