"""One round of the design loop for one candidate linkage (docs/design-loop.md "One round"): the hinge variants it
may draw (`variants`, `mixed`), its hinges placed and judged without polygons, drawn and judged on them
(`_Candidates`), validated (`_validated`), and what a validation teaches the next round (`learn`, `needed_scale`).
The loop that strings rounds together is memsyn_cli.design_loop."""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from dataclasses import field
from typing import Any

import numpy as np

from memsyn_cli import scale as scales
from memsyn_cli.checks import Check
from memsyn_cli.checks import check
from memsyn_cli.design_limits import limit
from memsyn_cli.hinges import substitute
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.kinematics import compensate as comp_
from memsyn_cli.layout import build
from memsyn_cli.layout import mask as masks
from memsyn_cli.prb import PrbLinkage


MAX_GROWTH = 2.0  # a re-size lengthens a beam by at most this factor per round


COARSE_TOL_UM = 0.05  # judging fit needs no 10 nm arcs; the drawn layout does


@dataclass
class _Judged:
    """A candidate judged as far as it got."""

    scale: float
    variant: tuple  # the hinge variant: its update of the spec's hinges, as sorted (key, value) items
    sweep: float
    hinges: list[Hinge]
    checks: list[Check]
    reached: str
    drawn: build.Drawn | None = None
    validation: Any = None
    figures: dict[str, float] = field(default_factory=dict)
    linkage: Any = None  # the compensated KinematicsResult drawn (None: the synthesis's linkage)
    hinge_checks: list[Check] = field(default_factory=list)  # the checks judged without polygons
    compensation: comp_.Compensation | None = None  # the compensation run that drew this linkage, or tried to
    validation_checks: list[Check] = field(default_factory=list)  # the validation's checks and the ceilings on it
    mask: masks.Mask | None = None  # the mask written from its final drawing, judged (`_Candidates.final`)

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    @functools.cached_property
    def die(self) -> tuple[float, float] | None:
        """Its drawn silicon's bounding box (`die_um`), measured once (the objective, the records and the choice
        all read it)."""
        return die_um(self.drawn)

    def failed(self) -> list[str]:
        return sorted({c.name + (f"[{c.location}]" if c.location else "") for c in self.checks if not c.passed})

    def scale_free(self) -> list[str]:
        return sorted({c.name for c in self.checks if not c.passed and c.name in scales.SCALE_FREE})


# a joint whose motion turns it at most this far (either way, margin not included) may take the multi-beam hinge in a
# mixed variant: the leaves' finite-rotation pole shifts about 1 µm per degree (docs/hinge.md "Multi-beam hinges"),
# so beyond ~20° their own drift outgrows an arc's translation under the joint forces
MIXED_MAX_ROTATION_DEG = 20.0


def variants(hspec, prb: PrbLinkage | None = None) -> list[tuple]:
    """The hinge variants the search may try, as updates of the spec's hinges (sorted items): the arc's sweeps
    (unless hinges.sweep_deg is given; the one that keeps its centre best first), then every other hinge type
    memsyn_cli.hinges.substitute knows that hinges.type allows, each sized as the substitution sizes it, then, for
    a linkage `prb` with hinges.type auto, the mixed variant (`mixed`: multi-beam where a joint turns little, arcs
    elsewhere)."""
    sweeps = ((float(hspec.sweep_deg),) if "sweep_deg" in hspec.model_fields_set
              else tuple(dict.fromkeys((*substitute.SWEEPS_DEG, float(hspec.sweep_deg)))))
    types = [t for t in substitute.HINGE_TYPES if hspec.type in ("auto", t)]
    arc = (("type", "arc"),) if len(types) > 1 else ()  # which type, where the substitution could choose another
    out = [(("sweep_deg", w), *arc) for w in sweeps] if "arc" in types or not types else []
    small = mixed(hspec, prb) if prb is not None and {"arc", "multi-beam"} <= set(types) else None
    out += [(("type", t),) for t in types if t != "arc"]
    # last, one mixed variant, its arcs the last sweep (the semicircle by default: the one whose profiles fit most
    # joints): judged where neither the arcs nor leaves everywhere pass at a scale, so that it only adds to the
    # search (a scale's validations are shared by its variants: MAX_VALIDATIONS_PER_SCALE)
    out += [(("joint_types", small), ("sweep_deg", sweeps[-1]), *arc)] if small else []
    return out


def mixed(hspec, prb: PrbLinkage) -> tuple | None:
    """The per-joint types of the mixed variant, as sorted (joint, type) items over hinges.joint_types: multi-beam
    at every joint the spec leaves free whose motion turns it at most MIXED_MAX_ROTATION_DEG, arcs at the others
    (with hinges.contact: bearing, their pins may bear). None when that is no mix (every free joint, or none)."""
    free = [j for j in prb.joints if j not in hspec.joint_types]
    small = [j for j in free if max(map(abs, prb.joints[j].range_deg)) <= MIXED_MAX_ROTATION_DEG]
    if not small or len(small) == len(free):
        return None
    return tuple(sorted({**hspec.joint_types, **dict.fromkeys(small, "multi-beam")}.items()))


def _label(variant: tuple) -> str:
    def one(k, v):
        if k == "joint_types":  # the mixed variant: name the joints of each type
            multi = [j for j, t in v if t == "multi-beam"]
            return f"multi-beam at {', '.join(multi)}, arc elsewhere"
        return f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}"

    return ", ".join(one(k, v) for k, v in variant)


def _hinge_figures(prb: PrbLinkage, hinges: list[Hinge]) -> dict[str, float]:
    if not hinges:
        return {}
    drift = max(h.drift_um / min(prb.links[l].length_um for l in h.beam_link) for h in hinges)
    return {"radius_um_max": max(h.size_um for h in hinges), "drift_fraction_max": drift,
            "hinge_strain_max": max(h.peak_strain_at_required for h in hinges)}


@dataclass(frozen=True)
class _Learnt:
    """What validations taught the loop about each joint's hinge."""

    strain: dict = field(default_factory=dict)  # joint -> device peak strain / pure-couple figure
    gap: dict = field(default_factory=dict)  # joint -> the clearance its pin needs (µm)

    def __bool__(self) -> bool:
        return bool(self.strain or self.gap)


def box_um(bounds) -> tuple[float, float] | None:
    """The bounding box [x, y] (µm) of boxes (xmin, ymin, xmax, ymax); None for none. The one measure of a die:
    of the drawn bodies here (`die_um`), of the written device and anchor layers in memsyn_cli.pipeline."""
    b = np.array([tuple(x) for x in bounds], float).reshape(-1, 4)
    return None if not len(b) else (float(b[:, 2].max() - b[:, 0].min()), float(b[:, 3].max() - b[:, 1].min()))


def die_um(drawn: build.Drawn | None) -> tuple[float, float] | None:
    """The drawn silicon's bounding box [x, y] (µm): every body and beam (the device layer; the anchors are the
    ground bodies, inside it)."""
    if drawn is None:
        return None
    return box_um(g.bounds for g in (*drawn.bodies.values(), *drawn.beams.values()) if not g.is_empty)


def linkage_span_um(prb: PrbLinkage, s: float) -> tuple[float, float]:
    """The joints' bounding box at the drawn configuration, scaled: a lower bound of the die at scale s (every
    joint lies inside the silicon drawn around it)."""
    xy = np.array([j.xy_um for j in prb.joints.values()]) * s
    return float(np.ptp(xy[:, 0])), float(np.ptp(xy[:, 1]))


class _Candidates:
    """Judging one linkage stage by stage. Hinge sizes are scale-free: kept per (variant, adjustments)."""

    def __init__(self, prb, spec, material, process=None, hspec=None, linkage=None, shift=None):
        self.prb, self.spec, self.material = prb, spec, material
        self.process = process or spec.process
        self.hspec = hspec or spec.hinges
        self.linkage = linkage  # a compensated synthesis (KinematicsResult) whose prb this is, or None
        self.shift = shift  # its target shifts (rad, the free pairs), or None: the spec's targets
        self.compensation: comp_.Compensation | None = None  # the record of the run that chose this linkage
        self._sizes: dict = {}

    def hinge_spec(self, variant: tuple):
        update = dict(variant)
        if "joint_types" in update:  # kept as sorted items in the variant (hashable), a mapping in the spec
            update["joint_types"] = dict(update["joint_types"])
        return self.hspec.model_copy(update=update)

    def joint_types(self, variant: tuple) -> dict[str, str]:
        """The hinge type the variant draws at each joint (hinges.joint_types over hinges.type; auto: the arc)."""
        hs = self.hinge_spec(variant)
        return {j: hs.joint_types.get(j, "arc" if hs.type == "auto" else hs.type) for j in self.prb.joints}

    def sizes(self, variant: tuple, learnt: _Learnt | None = None):
        learnt = learnt or _Learnt()
        key = (variant, tuple(sorted(learnt.strain.items())), tuple(sorted(learnt.gap.items())))
        if key not in self._sizes:
            self._sizes[key] = substitute.size(self.prb, self.material, self.process, self.hinge_spec(variant),
                                               self.spec.layout, learnt.strain, learnt.gap)
        return self._sizes[key]

    def cheap(self, s: float, variant: tuple, learnt: _Learnt | None = None) -> _Judged:
        """Place the hinges and judge them without polygons."""
        scaled = self.prb.scaled(s)
        hinges = substitute.place(scaled, self.sizes(variant, learnt), self.material, self.process)
        hs = self.hinge_spec(variant)
        hc = substitute.checks(hinges, self.material, scaled, hs)
        return _Judged(s, variant, float(hs.sweep_deg), hinges, hc, "hinges", figures=_hinge_figures(scaled, hinges),
                       linkage=self.linkage, hinge_checks=hc, compensation=self.compensation)

    def draw(self, j: _Judged, tol: float) -> _Judged:
        d = build.draw(self.prb.scaled(j.scale), j.hinges, tol, self.process.trench_um, self.process.min_line_um,
                       self.process, build.link_sizing(self.spec))
        die = die_um(d)
        figures = {**j.figures, "die_x_um": die[0], "die_y_um": die[1]} if die else j.figures
        return dataclasses.replace(j, checks=j.hinge_checks + d.checks + _die_ceiling(die, self.spec.design),
                                   reached="drawn", drawn=d, figures=figures)

    def drawn(self, s: float, variant: tuple, learnt: _Learnt) -> _Judged:
        """Cheap, then drawn with coarse arcs: as far as the candidate passes (what validation needs)."""
        j = self.cheap(s, variant, learnt)
        return self.draw(j, COARSE_TOL_UM) if j.passed else j

    def final(self, j: _Judged, tol: float) -> _Judged:
        """A candidate that passed everything, drawn at the spec's arc tolerance (the layout written) and
        judged again on those polygons; its validation kept (it depends on the hinges, not the polygons); then
        its modes (`modes_failed`) and the mask written from it (`masked`), each only while it still passes."""
        d = self.draw(j, tol)
        d = dataclasses.replace(d, checks=d.checks + j.validation_checks, reached=j.reached, validation=j.validation)
        d = dataclasses.replace(d, checks=d.checks + self.modes_failed(d)) if d.passed else d
        return self.masked(d) if d.passed else d

    def masked(self, j: _Judged) -> _Judged:
        """The mask that would be written for drawn candidate j (memsyn_cli.layout.mask: framed, judged by
        `layout-valid` and memsyn's DRC), kept with it for the pipeline to write; its failed checks join the
        candidate's, so a mask the DRC refuses is not the candidate's pass and the loop tries its next hinge
        variant and scale (guidance_5pose's poses halved at scale 2 on RIE: the 220° arc at L leaves a 5.4–8.5 µm
        slot against the input link, drc-notch). A DRC failure is not scale-free (scale.SCALE_FREE): the slots and
        webs it finds lie between hinges and links, which a scale or another variant moves. The actuator, drawn
        later by the pipeline, is not on it: the pipeline judges the mask again when there is one.

        The SOI release is left to the pipeline (mask.released), measured on fourbar_function's SOI variant: its
        check is 2.6 s of a mask's 14 s, but as a judgement of the loop it sent the search up every scale (the
        mixed variant's mask leaves a patch of the coupler unreleased, release-free, at 4×, 6× and 8× alike: each
        mask 20–70 s there), past 25 minutes where the loop without it ends in 4."""
        spec = self.spec if self.process is self.spec.process else self.spec.model_copy(update={"process": self.process})
        m = masks.of_device(self.prb.scaled(j.scale), j.drawn, spec, release=False)
        return dataclasses.replace(j, checks=j.checks + m.failed, mask=m)

    def modes_failed(self, j: _Judged) -> list[Check]:
        """`modal-ratio` when the drawn, validated device fails it (else nothing: the pipeline judges and
        reports the chosen device's modes, memsyn_cli.validation.modal): the modes are the drawn bodies' and
        hinges', so a design that passes everything else but rings too near its mechanism mode is not the
        candidate's pass, and the loop tries its next hinge variant and scale (guidance_3pose: ratio 2.98
        against 3 with the 220° arcs)."""
        vs = self.spec.validation
        if j.validation is None or j.drawn is None or not vs.modal:
            return []
        from memsyn_cli.validation import modal

        dm = modal.of_device(self.prb.scaled(j.scale), j.hinges, j.drawn.bodies, self.spec, self.material)
        c = modal.mode_check(dm, vs.min_mode_ratio, vs.judge_out_of_plane_modes)
        return [] if c.passed else [c]

    def fits(self, s: float, variant: tuple) -> _Judged:
        """Whether the candidate fits as first sized (no validation)."""
        return self.drawn(s, variant, _Learnt())


def _die_ceiling(die, dspec) -> list[Check]:
    if dspec.max_die_um is None or die is None:
        return []
    (x, y), (mx, my) = die, dspec.max_die_um
    return [check("design-max-die", x <= mx and y <= my, f"the drawn silicon spans {x:.0f} × {y:.0f} µm "
                  f"(design.max_die_um {mx:g} × {my:g} µm)")]


def _input_ceilings(v, dspec) -> list[Check]:
    out = []
    for key, limit, unit in (("input_torque_uNum_max", dspec.max_input_torque_uNum, "µN·µm"),
                             ("input_force_uN_max", dspec.max_input_force_uN, "µN")):
        val = getattr(v, key, None)
        if limit is not None and val is not None:
            name = "design-max-input-" + ("torque" if "torque" in key else "force")
            out.append(check(name, val <= limit, f"the drawn device needs {val:.4g} {unit} at its input "
                             f"(design.{key.replace('input_', 'max_input_').removesuffix('_max')} {limit:g} {unit})"))
    return out


def _validated(j: _Judged, v, dspec) -> _Judged:
    vc = list(v.checks) + _input_ceilings(v, dspec)
    return dataclasses.replace(j, checks=j.checks + vc, reached="validated", validation=v,
                               figures={**j.figures, **validation_figures(v)}, validation_checks=vc)


def _compensable(j: _Judged) -> bool:
    """A validated device that misses its target while following its linkage through the whole range."""
    failed = {c.name for c in j.checks if not c.passed}
    return "validation-target" in failed and "validation-converged" not in failed


def _point_errors(p, cands: _Candidates, j: _Judged):
    """The device's error (rad) at the free precision configurations, or None where one is not reached."""
    r = comp_.point_errors(p, cands.prb, j.validation)[p.free]
    return None if np.any(~np.isfinite(r)) else r


def _target(v) -> tuple[float | None, float | None]:
    """The device's error against the spec's target, and its budget (angles or µm, whichever the task has;
    a task with both, guidance: the one furthest over its budget)."""
    budget = getattr(v, "budget", {}) or {}
    worst = (None, None)
    for key in ("target_error_deg_max", "target_error_um_max", "path_error_um_max"):
        val = getattr(v, key, None)
        if val is not None and key in budget and budget[key] > 0:
            if worst[0] is None or float(val) / float(budget[key]) > worst[0] / worst[1]:
                worst = (float(val), float(budget[key]))
    return worst


def needed_scale(seen: list[tuple[float, float]], budget: float) -> float:
    """The scale at which the device's error would meet the budget (with a 10 % margin). The error
    falls as a power of the scale: the joint forces fall as 1/L and the hinges' translation with them,
    against links L long. The power is measured from the last two validated scales (1 from one)."""
    (s1, e1) = seen[-1]
    p = 1.0
    if len(seen) >= 2:
        s0, e0 = seen[-2]
        if s1 > s0 and e0 > e1 > 0:
            p = min(2.0, max(0.5, math.log(e0 / e1) / math.log(s1 / s0)))
    return s1 * (1.1 * e1 / budget) ** (1 / p) if e1 > budget > 0 else s1


def learn(learnt: _Learnt, j: _Judged, material) -> tuple[_Learnt, str]:
    """Hinge sizes from a failed validation. A beam whose strain under the joint forces (axial and
    force-induced bending included) exceeds the limit is lengthened by that ratio over the
    pure-couple figure it was sized by (bending strain ~ 1/R at a given rotation), with a 2 % margin.
    A joint whose pin meets its socket gets the clearance its pin used, a quarter more and 0.5 µm:
    the pin and socket part as the hinge's rotation centre drifts, which no scale changes. (Not while
    the target is missed too: a wider clearance means a larger, softer arc, and a larger device, which
    the target asks for, may open the gap by itself.)"""
    strain, gap, what = dict(learnt.strain), dict(learnt.gap), []
    failed = {c.name for c in j.checks if not c.passed}
    by_joint = {h.joint: h for h in j.hinges}
    at_corner = corner_strain_ratio(j.validation)
    for hv in j.validation.hinges:
        h = by_joint.get(hv.joint)
        if h is None:
            continue
        peak = hv.peak_strain * at_corner  # root factor included (validation.roots.apply), at the worst etch corner
        if "validation-strain" in failed and peak > material.strain_limit and h.peak_strain_at_required > 0:
            old = strain.get(hv.joint, 1.0)  # still over: at least the remaining excess on top of what was learnt
            f = max(peak / h.peak_strain_at_required, old * peak / material.strain_limit) * 1.02
            f = min(f, MAX_GROWTH * old)  # a step at a time: the beam model's strain is not linear that far
            if f > old:
                strain[hv.joint] = f
                what.append(f"beam {hv.joint} sized for {f:.2f}× the pure-couple strain")
        if "validation-contact" in failed and "validation-target" not in failed and hv.min_gap_um <= 0:
            g = h.gap_um + 1.25 * -hv.min_gap_um + 0.5
            gap[hv.joint] = g
            what.append(f"joint {hv.joint} clearance {h.gap_um:.1f} → {g:.1f} µm")
    return _Learnt(strain, gap), "; ".join(what)


def corner_strain_ratio(v) -> float:
    """The worst etch corner's peak strain over the nominal one (at least 1): the corners
    (validation.corners, judged once the nominal device passes) record only the device's peak, so each
    joint's nominal strain is scaled by it. Without it a device failing `validation-strain` at a corner
    only (nominal peak under the limit) was never re-sized, and the loop gave the candidate up."""
    nominal = getattr(v, "peak_strain_max", 0.0) or 0.0
    worst = max((c.peak_strain_max for c in getattr(v, "corners", None) or []), default=0.0)
    return max(worst / nominal, 1.0) if nominal > 0 else 1.0


def validation_figures(v) -> dict[str, float]:
    """The validation's headline numbers, for the loop's record."""
    out = {}
    for key in ("target_error_deg_max", "path_error_um_max", "function_error_deg_max", "peak_strain_max",
                "input_torque_uNum_max", "input_force_uN_max", "min_gap_um"):
        val = getattr(v, key, None)
        if isinstance(val, (int, float)) and math.isfinite(val):
            out[key] = float(val)
    return out

