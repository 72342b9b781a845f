"""Compliance-compensated synthesis of position tasks: the device, not its linkage, through the spec's poses
(rigid-body guidance) or timed path points.

The exact synthesis (memsyn_cli.kinematics.burmester_finite, path_timed: displacement matrices, seed
"Functional Synthesis of a New Class of Micro Electro-Mechanical Systems", §2.2) puts the linkage's guided
point through the targets T_k; the drawn device is off by a compliance error c_k there (its hinges translate
under the joint forces). Compensation synthesises through shifted targets T_k + δ_k instead, with the same
free choices (the same fixed pivots: exact for 3 poses / 3 timed points, re-snapped onto the moved curves for
4, the nearest Burmester pair for 5), so that the device's error

    e_k(δ) = (device's guided point and body angle at configuration k) − T_k = δ_k + c_k(δ)

vanishes. The rigid part of ∂e/∂δ is the identity (the linkage passes through T_k + δ_k exactly), so the
secant iteration of memsyn_cli.kinematics.compensate (Broyden from the identity, one exact synthesis, one
drawing and one validation per step) runs unchanged; the design loop drives it (design_loop._compensate).

Units: x holds the free shifts with positions in units of `unit_um` = max_position_error_um /
max_angle_error_deg (in rad) and angles in rad, so that a residual of 1 budget in position weighs as one
budget in angle, and the loop's step cap (compensate.MAX_STEP_DEG, read in these units) is
MAX_STEP_DEG° in angle and the same fraction of `unit_um` in position. The reference configuration (the
drawn one, unloaded) has no error and no shift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

PROBE_UM = 0.5  # the step of a target (µm; its angle equivalent for angles) when the first Jacobian is measured


@dataclass(frozen=True)
class PoseProblem:
    kind: str  # "guidance" (targets x, y, θ) | "path" (targets x, y)
    targets: np.ndarray  # the spec's targets: (n, 3) poses (µm, µm, rad) or (n, 2) path points (µm)
    reference: int  # the drawn configuration: its shift stays 0
    unit_um: float  # µm per unit of a position shift in x
    scale: float  # drawn / synthesised
    freedoms: dict  # the free choices kept: centre points (input, output) and circle points, or the pivots
    sigma: float = 1.0  # ∂e/∂δ of the rigid linkage: the identity
    probe: Callable | None = None  # x -> the device's errors at the free targets (one validation), or None

    def start_jacobian(self) -> np.ndarray | None:
        """The first Jacobian ∂e/∂x, measured: the rigid part is the identity, but here the compliance moves
        with the targets as much as the targets do (the exact synthesis through close poses changes the
        links by several µm per µm of a target, and the hinges' translation with them: off-diagonal terms
        near 1 were measured on specs/path_timed.yaml), so the identity start steps the wrong way. One
        validation per free target component, each a step of PROBE_UM (or its angle equivalent); None
        (the identity) when a probed linkage does not validate."""
        if self.probe is None:
            return None
        r0 = self.probe(np.zeros(len(self.free)))
        if r0 is None:
            return None
        h = PROBE_UM / self.unit_um
        cols = []
        for i in range(len(self.free)):
            x = np.zeros(len(self.free))
            x[i] = h
            r = self.probe(x)
            if r is None:
                return None
            cols.append((r - r0) / h)
        return np.array(cols).T

    @property
    def dims(self) -> int:
        return self.targets.shape[1]

    @property
    def phi(self) -> np.ndarray:  # one entry per target configuration (compensate.record's length)
        return np.zeros(len(self.targets))

    @property
    def exact(self) -> list[int]:
        """The targets the re-synthesis passes exactly (the others are measured, not moved)."""
        from memsyn_cli.kinematics.burmester_finite import exact_subset

        return exact_subset(len(self.targets), self.reference)

    @property
    def free(self) -> np.ndarray:
        m = self.dims
        return np.array([k * m + i for k in self.exact if k != self.reference for i in range(m)], int)

    def shifts(self, x: np.ndarray) -> np.ndarray:
        """All targets' shifts, flattened (units of x) from the free ones."""
        d = np.zeros(self.targets.size)
        d[self.free] = x
        return d

    def describe(self, x: np.ndarray) -> str:
        """The shifts in words, for the loop's record: the largest target move in position (and angle)."""
        d = self.shifted(x) - self.targets
        text = f"targets moved by up to {float(np.max(np.hypot(d[:, 0], d[:, 1]))):.3g} µm"
        return text + (f" and {float(np.degrees(np.max(np.abs(d[:, 2])))):.3g}°" if self.dims == 3 else "")

    def shifted(self, x: np.ndarray) -> np.ndarray:
        """The targets the synthesis goes through: positions in µm, angles in rad."""
        d = self.shifts(x).reshape(self.targets.shape).copy()
        d[:, :2] *= self.unit_um
        return self.targets + d

    def point_errors(self, prb, validation) -> np.ndarray:
        """The device's error at each target configuration (units of x), NaN where a step is missing: the
        drawn device's guided point (validation curves, drawn frame) against the spec's target."""
        curves = validation.curves
        t = np.asarray(curves["input_deg"], float)
        dev = np.asarray(curves["point"]["device"], float) / self.scale
        ang = curves.get("target_error_deg") or []
        out = np.full(self.targets.shape, np.nan)
        for k, c in enumerate(prb.joints["D"].rotation_deg):
            i = int(np.argmin(np.abs(t - c)))
            if abs(t[i] - c) >= 1e-9:
                continue
            out[k, :2] = (dev[i] - self.targets[k, :2]) / self.unit_um
            if self.dims == 3:
                out[k, 2] = math.radians(ang[i]) if i < len(ang) and ang[i] is not None else np.nan
        return out.ravel()

    def record(self, it, kin, scale: float, sweep: float, stop: str):
        from memsyn_cli.kinematics.compensation import Compensation

        x = it.x if kin is not None else np.zeros(len(self.free))
        tg = self.shifted(x)
        fit = (kin.report.get("refit") or {}) if kin is not None else {}
        if fit:  # what the linkage passes: the shifted targets where exact, its nearest pose elsewhere
            tg = np.array(fit.get("poses") or fit["points"], float)
            if self.dims == 3:
                tg[:, 2] = np.radians(tg[:, 2])
        d = tg - self.targets
        return Compensation(
            method=f"broyden-secant on the {'pose targets' if self.kind == 'guidance' else 'path points'}, exact "
                   "synthesis with the same pivots each iteration (residual in angle-equivalent degrees: µm × "
                   "max_angle_error_deg / max_position_error_um)",
            scale=scale, sweep_deg=sweep, iterations=max(0, len(it.history) - 1),
            residual_deg=[float(v) for v in it.history], target_error_deg=it.targets,
            correction_deg=[float(math.degrees(v)) for v in (d[:, 2] if self.dims == 3 else np.zeros(len(d)))],
            pairs_deg=[], lengths_um={} if kin is None else {n: float(l.length_um) for n, l in kin.prb.links.items()},
            K=[], jacobian=[[float(v) for v in row] for row in it.J], applied=kin is not None, stop=stop,
            targets=[[float(v) for v in (*r[:2], *np.degrees(r[2:]))] for r in tg],
            correction_um=[[float(v) for v in r[:2]] for r in d], freedoms=self.freedoms)


def problem(spec, kin) -> PoseProblem:
    """The compensation problem of a guidance or timed-path synthesis, with its free choices as drawn."""
    syn = spec.synthesis
    scale = 1.0 if spec.layout.scale == "auto" else float(spec.layout.scale)
    unit = syn.max_position_error_um / math.radians(syn.max_angle_error_deg)
    rep = kin.report
    fb = rep["fourbars"][rep.get("chosen", 0)]
    dy = rep["dyads"]
    pair = [dy[fb["input_dyad"]], dy[fb["output_dyad"]]]
    free = {"center_points_um": [list(d["center_um"]) for d in pair],
            "circle_points_um": [list(d["circle_um"]) for d in pair]}
    if kin.method == "burmester-finite":
        from memsyn_cli.kinematics.burmester_finite import pose_array

        return PoseProblem("guidance", pose_array(syn), kin.prb.reference, unit, scale, free)
    P = np.array([[p.x_um, p.y_um] for p in syn.points])
    return PoseProblem("path", P, kin.prb.reference, unit, scale, free)


def resynthesise(p: PoseProblem, x: np.ndarray, synthesis):
    """The exact linkage through the shifted targets with the same free choices (InputError if none)."""
    tg = p.shifted(x)
    c, u = (np.asarray(p.freedoms[k], float) for k in ("center_points_um", "circle_points_um"))
    if p.kind == "guidance":
        from memsyn_cli.kinematics.burmester_finite import refit

        return refit(synthesis, tg, c, u, p.reference, p.unit_um)
    from memsyn_cli.kinematics.path_timed import refit

    return refit(synthesis, tg, c, p.reference)


class _Sizing:
    """The hinges as the design loop first sizes and places them (its first sweep, no re-sizing)."""

    def __init__(self, spec):
        from memsyn_cli.hinges.substitute import SWEEPS_DEG
        from memsyn_cli.mechanics.materials import resolve

        self.spec, self.material = spec, resolve(spec.material)
        hs = spec.hinges
        self.hspec = hs if "sweep_deg" in hs.model_fields_set else hs.model_copy(update={"sweep_deg": SWEEPS_DEG[0]})
        self.scale = 1.0 if spec.layout.scale == "auto" else float(spec.layout.scale)

    def hinges(self, prb):
        from memsyn_cli.hinges import substitute

        sp = self.spec
        sizes = substitute.size(prb, self.material, sp.process, self.hspec, sp.layout, {}, {})
        scaled = prb.scaled(self.scale)
        hinges = substitute.place(scaled, sizes, self.material, sp.process)
        return hinges, substitute.checks(hinges, self.material, scaled, self.hspec)


def checked(spec, resynth) -> Callable:
    """resynth, refusing (InputError) a linkage whose hinges fail their own checks (drift, range, fit: judged
    without polygons): the design loop then halves the step (compensate.accepted, HALVINGS), where a device
    drawn from it would only fail and end the run."""
    from memsyn_cli.errors import InputError

    sizing = _Sizing(spec)

    def run(x):
        kin = resynth(x)
        bad = sorted({c.name + (f"[{c.location}]" if c.location else "") for c in sizing.hinges(kin.prb)[1]
                      if not c.passed})
        if bad:
            raise InputError("the hinges of the linkage through the shifted targets fail " + ", ".join(bad),
                             "synthesis")
        return kin
    return run


def prober(spec, kin, resynth, validator) -> Callable:
    """x -> the device's errors at the free targets (units of x), or None: the linkage through the shifted
    targets, its hinges sized and placed as the design loop first sizes them, validated. No polygons: the
    validation needs the hinges only."""
    from memsyn_cli.errors import InputError

    sizing = _Sizing(spec)

    def probe(x):
        try:
            k = resynth(x) if np.any(x) else kin
            v = validator(k)(sizing.scale, sizing.hinges(k.prb)[0])
        except InputError:
            return None
        p = problem(spec, k)
        r = p.point_errors(k.prb, v)[p.free]
        return None if not np.all(np.isfinite(r)) else r
    return probe
