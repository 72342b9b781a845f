"""What the design search records and returns (design.json `design_loop[]`, `candidates[]`, `design`; the outcome
drawn): the typed records of memsyn_cli.design_loop, and the outcome of a judged design with its own checks."""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from typing import Any
from typing import Callable
from typing import Literal

from pydantic import Field

from memsyn_cli import scale as scales
from memsyn_cli.checks import Check
from memsyn_cli.checks import check
from memsyn_cli.design_rounds import _Judged, _label
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.kinematics import compensate as comp_
from memsyn_cli.layout import build
from memsyn_cli.layout.mask import Mask
from memsyn_cli.prb import PrbLinkage
from memsyn_cli.spec.base import Strict


class LoopRound(Strict):
    """One round of the design loop, as design.json `design_loop[]` records it."""

    round: int
    candidate: int = 1  # the linkage judged: its rank by the synthesis's linkage measures (candidates[].rank)
    scale: float
    sweep_deg: float
    hinge: str = ""  # the hinge variant judged: its update of the spec's hinges (e.g. "sweep_deg 220")
    changed: str  # what this round changed from the candidate's round before
    reached: Literal["hinges", "drawn", "validated"]  # the last stage it was judged at
    passed: bool
    failed: list[str] = Field(default_factory=list)  # the checks that stopped it
    figures: dict[str, float] = Field(default_factory=dict)
    stop: str = ""  # why the loop went on, or stopped, after this round


class CandidateRecord(Strict):
    """One linkage the design search judged, as design.json `candidates[]` records it."""

    rank: int  # by the synthesis's cheap linkage measures, 1 = best (kinematics `candidate.rank`)
    freedoms: dict[str, Any] = Field(default_factory=dict)  # what the synthesis chose freely (start angles, branch, ...)
    measures: dict[str, float] = Field(default_factory=dict)  # the linkage measures it was ranked by
    reached: Literal["linkage", "hinges", "drawn", "validated"]  # how far its best design got ("linkage": never placed)
    scale: float | None = None  # the drawn scale of its best design
    sweep_deg: float | None = None  # and its hinge sweep
    hinge: str = ""  # its hinge variant
    joint_types: dict[str, str] = Field(default_factory=dict)  # the hinge type drawn at each joint (arc, multi-beam)
    die_um: tuple[float, float] | None = None  # its drawn silicon's bounding box [x, y] (µm), when it was drawn
    figures: dict[str, float] = Field(default_factory=dict)  # target error, input torque, strain of its best design
    objective_value: float | None = None  # by design.objective (area mm², torque µN·µm or µN, margin), when passed
    passed: bool
    rounds: list[int] = Field(default_factory=list)  # its rounds in design_loop[]
    verdict: str  # "chosen: why", or why it lost


class DesignChoice(Strict):
    """design.json `design`: what the search optimised, and what it chose."""

    objective: Literal["area", "torque", "margin"]
    objective_unit: str  # mm² (die bounding box), µN·µm or µN (validated input torque or force), 1 (margin)
    objective_value: float | None = None  # the chosen design's; None when nothing passed or it was not measured
    die_um: tuple[float, float] | None = None  # bounding box of the drawn silicon, device and anchor layers [x, y]
    chosen: int  # candidates[].rank of the linkage drawn
    why: str


@dataclass(frozen=True)
class Candidate:
    """A linkage the search may draw: its PRB linkage, the validation of a device drawn from it and its compensator."""

    prb: PrbLinkage
    validate: Callable | None = None  # (scale, hinges) -> Validation; None: validation off
    compensation: comp_.Compensator | None = None  # function generators: the compensation of this linkage
    rank: int = 1
    freedoms: dict = field(default_factory=dict)
    measures: dict = field(default_factory=dict)
    checks: tuple = ()  # the synthesis's own checks of this linkage


@dataclass(frozen=True)
class Outcome:
    scale: float
    hinges: list[Hinge]
    drawn: build.Drawn | None  # the device at the spec's arc tolerance; None if it was never drawn
    checks: list[Check]
    rounds: list[LoopRound]
    motion_note: str | None = None  # set when a position task is drawn at a scale other than 1
    validation: Any = None  # the validation of the drawn device, when there is one
    linkage: Any = None  # the compensated synthesis (KinematicsResult) the device is drawn from; None: the spec's
    compensation: comp_.Compensation | None = None  # the compensation run of the candidate drawn, when one ran
    mask: Mask | None = None  # the mask written from its final drawing and its checks (the loop judged it)

    @property
    def prb(self) -> PrbLinkage | None:
        """The linkage drawn, when compensation changed it (None: the synthesis's own)."""
        return None if self.linkage is None else self.linkage.prb

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)


@dataclass(frozen=True)
class Search:
    """The design search's result: the design drawn, which candidate it is, and every candidate's record."""

    outcome: Outcome
    index: int  # position in the candidates given of the one drawn
    records: list[CandidateRecord]
    choice: DesignChoice


def _chosen(j: _Judged, lspec, angles: bool) -> str:
    if lspec.scale == "auto" and angles:
        return (f"scale {j.scale:g}: the smallest standard scale at which every check passes "
                f"(hinge {_label(j.variant)})")
    if lspec.scale == "auto":
        return "scale 1: the spec's positions are drawn as given (a task of positions is never rescaled by auto)"
    return f"scale {j.scale:g}, as the spec asks"


def _own(j: _Judged) -> comp_.Compensation | None:
    """The compensation record of the design drawn, and only its own: the run at its scale and hinge variant (its
    sweep and its label: a mixed variant shares the arcs' sweep) that drew its linkage (applied), or that was tried
    on the synthesis's linkage drawn (not applied); else none."""
    c = j.compensation
    if c is None or (c.scale, c.sweep_deg, c.hinge) != (j.scale, j.sweep, _label(j.variant)) \
            or c.applied != (j.linkage is not None):
        return None
    if c.applied and c.lengths_um != {n: float(l.length_um) for n, l in j.linkage.prb.links.items()}:
        return None
    return c


def _finish(j: _Judged, rounds, angles, lspec, ok: bool, text: str, name: str = "scale",
            extra: list[Check] | None = None) -> Outcome:
    checks = j.checks + [check(name, ok, text)] + list(extra or [])
    c = _own(j)
    if c is not None:
        checks.append(check("compensation", True,
                            (f"compliance-compensated synthesis: {c.iterations} iterations, the device's error at the "
                             f"precision points {c.residual_deg[0]:.3g}° → {min(c.residual_deg):.3g}°; output targets "
                             f"corrected by [{', '.join(f'{v:+.3g}' for v in c.correction_deg)}]° ({c.stop})")
                            if c.applied else f"compliance-compensated synthesis tried ({c.iterations} iterations, "
                            f"{c.stop}); the device drawn is the synthesis's own linkage"))
    return Outcome(j.scale, j.hinges, j.drawn if j.reached != "hinges" else None, checks, rounds,
                   scales.motion_note(j.scale, angles), j.validation, j.linkage, c, j.mask)

