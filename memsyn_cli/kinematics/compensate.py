"""Compliance-compensated synthesis of function generators: the device, not its linkage, through the spec's points.

The synthesis (*"Functional Synthesis of a New Class of Micro Electro-Mechanical Systems"*, §4.1,
"Application of the Freudenstein's Equation", Eqs. (6)-(7); textbook form in
memsyn_cli.kinematics.freudenstein) makes a rigid linkage whose output takes the angles ψ_k at the
inputs φ_k exactly. The drawn device departs from that linkage: its hinges translate under the
joint forces, so at φ_k its output is off by a compliance error c_k. Compensation asks Freudenstein
for a linkage through shifted targets ψ_k + δ_k instead, chosen so that the *device's* error

    e_k(δ) = (device output at φ_k) − ψ_k                       (four-bar: the output link's angle)
    e_k(δ) = (device platform rotation at φ_k) + (ψ_k − ψ_ref)  (the seed's platform, ψ clockwise)

vanishes. With the linkage exact through the shifted points, e_k(δ) = σ (δ_k − δ_ref) + c_k(δ), where
σ = +1 for the four-bar and −1 for the platform (the seed measures ψ clockwise in the layout): the
rigid part of the Jacobian is σ·I exactly, and only c_k's dependence on δ is unknown. The reference
configuration (the drawn one) has e_ref = 0 by construction, so δ_ref = 0 and the unknowns are the
other shifts. Each iteration is one exact Freudenstein synthesis, one placing of the hinges, one
drawing and one validation; the Jacobian starts at σ·I and is updated by Broyden's (secant) rule
from the validations already run — no finite-difference probing:

    δ ← δ − J⁻¹ e(δ),    J ← J + (Δe − J Δδ) Δδᵀ / (ΔδᵀΔδ).

The loop that runs it is memsyn_cli.design_loop (one visible step of `design()`); this module is the
maths: the problem read from the synthesis, the re-synthesis, the errors at the precision points,
the Broyden iteration and the record design.json carries.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from memsyn_cli.kinematics.compensation import Compensation  # noqa: F401  (design.json reads it from here too)

MAX_ITERATIONS = 8  # validations one compensation run may spend
MAX_STEP_DEG = 10.0  # largest change of a target angle in one iteration (the secant model is local)
STALL = 0.8  # the residual must fall below this fraction of the best so far, or the iteration counts as stalled
STALLS = 2  # this many stalled iterations in a row end the run


@dataclass(frozen=True)
class Problem:
    """The precision pairs compensation moves, read from the synthesis."""

    kind: str  # "fourbar" | "platform"
    phi: np.ndarray  # rad: the spec's input angles (function angles)
    psi: np.ndarray  # rad: the spec's output angles
    reference: int  # the drawn configuration: its shift stays 0
    sigma: float  # ∂e_k/∂δ_k of the rigid linkage: +1 four-bar, −1 platform (see the module docstring)
    fmap: object = None  # freudenstein.FunctionMap when the spec gives a function

    @property
    def free(self) -> np.ndarray:
        return np.array([k for k in range(len(self.phi)) if k != self.reference], int)

    def shifts(self, x: np.ndarray) -> np.ndarray:
        """All pairs' shifts (rad) from the free ones."""
        d = np.zeros(len(self.phi))
        d[self.free] = x
        return d

    def describe(self, x: np.ndarray) -> str:
        """The shifts in words, for the loop's record."""
        return f"output targets shifted by [{', '.join(f'{v:+.3g}' for v in np.degrees(self.shifts(x)))}]°"


def problem(spec, kinematics: dict, prb) -> Problem | None:
    """The compensation problem of a Freudenstein synthesis, or None for any other method."""
    if kinematics.get("method") != "freudenstein" or prb is None:
        return None
    pts = np.radians(np.asarray(kinematics["precision_points_deg"], float))
    kind = "platform" if "platform" in prb.links else "fourbar"
    fmap = None
    if kind == "fourbar" and spec.synthesis.function is not None:
        from memsyn_cli.kinematics.freudenstein import FunctionMap

        fr = kinematics.get("function") or {}
        fmap = FunctionMap(spec.synthesis.function, math.radians(fr["phi_range_deg"][0]),
                           math.radians(fr["psi_range_deg"][0]))
    return Problem(kind, pts[:, 0], pts[:, 1], prb.reference, -1.0 if kind == "platform" else 1.0, fmap)


def resynthesise(p: Problem, x: np.ndarray, mechanism, synthesis):
    """The exact Freudenstein linkage through (φ_k, ψ_k + δ_k): a KinematicsResult (InputError if none)."""
    from memsyn_cli.kinematics import freudenstein as fd

    psi = p.psi + p.shifts(x)
    if p.kind == "platform":
        return fd._platform(mechanism, synthesis, p.phi, psi)
    return fd._fourbar(mechanism, synthesis, p.phi, psi, p.fmap)


HALVINGS = 3  # a step to a linkage the synthesis refuses is halved up to this many times


def accepted(resynth, x: np.ndarray):
    """(KinematicsResult, "") for the linkage through the shifted targets, or (None, why it is refused): no real
    linkage, a branch defect, or a failed check of its own (transmission, joint rotation, assembly over the
    range). The linkage's structural error against the spec's function is not judged here: it departs from
    the function on purpose, and the device's error is what the validation judges."""
    from memsyn_cli.errors import InputError

    try:
        kin = resynth(x)
    except InputError as exc:
        return None, exc.message
    bad = sorted({c.name for c in kin.checks if not c.passed and c.name != "structural-error"})
    if "structural_error_deg_max" in kin.report and kin.report["structural_error_deg_max"] is None:
        bad.append("assembly over the whole input range")
    return (None, "fails " + ", ".join(bad)) if bad else (kin, "")


def point_errors(p: Problem, prb, validation) -> np.ndarray:
    """The device's target error (rad) at each precision configuration, from the validation's curves."""
    from memsyn_cli.validation.analysis import roles

    if not isinstance(p, Problem):  # a position task's problem measures its own errors
        return p.point_errors(prb, validation)

    curves = validation.curves
    t = np.asarray(curves["input_deg"], float)
    err = curves.get("target_error_deg") or []
    primary = roles(prb, "freudenstein").primary
    out = np.full(len(p.phi), np.nan)
    for k, c in enumerate(prb.joints[primary].rotation_deg):
        i = int(np.argmin(np.abs(t - c)))
        if abs(t[i] - c) < 1e-9 and err[i] is not None:
            out[k] = math.radians(err[i])
    return out


@dataclass
class Broyden:
    """The secant iteration on the free shifts x (rad) for the device's errors r(x) (rad)."""

    J: np.ndarray
    x: np.ndarray
    last: tuple[np.ndarray, np.ndarray] | None = None  # (x, r) of the last observation, for the secant update
    history: list[float] = field(default_factory=list)  # residual (deg) per observation
    targets: list[float] = field(default_factory=list)  # target_error_deg_max per observation
    best: float = math.inf
    stalled: int = 0

    @classmethod
    def start(cls, p: Problem) -> "Broyden":
        """From σ·I (Freudenstein: the rigid part exactly), or the problem's own first Jacobian (position
        tasks measure theirs: memsyn_cli.kinematics.compensate_positions)."""
        n = len(p.free)
        J0 = p.start_jacobian() if hasattr(p, "start_jacobian") else None
        return cls(p.sigma * np.eye(n) if J0 is None else J0, np.zeros(n))

    def observe(self, x: np.ndarray, r: np.ndarray, target_deg: float) -> None:
        """An exact evaluation r(x): the secant update from the previous one, the residual recorded."""
        if self.last is not None:
            dx, dr = x - self.last[0], r - self.last[1]
            if float(dx @ dx) > 0:
                self.J = self.J + np.outer(dr - self.J @ dx, dx) / float(dx @ dx)
        self.last = (x.copy(), r.copy())
        res = math.degrees(float(np.max(np.abs(r)))) if len(r) else 0.0
        self.history.append(res)
        self.targets.append(float(target_deg))
        self.stalled = self.stalled + 1 if res > STALL * self.best else 0
        self.best = min(self.best, res)

    def forget(self) -> None:
        """The hinges changed (re-sized): the next observation is of another function, no secant pair across,
        and its residual is judged afresh (the Jacobian is kept: the compliance it learnt is much the same)."""
        self.last, self.best, self.stalled = None, math.inf, 0

    def step(self) -> np.ndarray:
        """The Newton step on the secant model from the last observation, at most MAX_STEP_DEG per target."""
        x, r = self.last
        try:
            dx = -np.linalg.solve(self.J, r)
        except np.linalg.LinAlgError:
            dx = -self.J.T @ r
        big = math.degrees(float(np.max(np.abs(dx)))) if len(dx) else 0.0
        if big > MAX_STEP_DEG:
            dx = dx * (MAX_STEP_DEG / big)
        return x + dx


@dataclass(frozen=True)
class Compensator:
    """What the design loop needs to compensate: the problem, a re-synthesis, and a validation of any linkage."""

    problem: Problem
    resynth: Callable  # x (free shifts, rad) -> KinematicsResult
    validator: Callable  # KinematicsResult -> (scale, hinges) -> Validation


def compensator(spec, kin, validator) -> Compensator | None:
    """The compensator of a synthesis (None unless validation and compensation are on, and the method is
    Freudenstein's, rigid-body guidance or the timed path)."""
    if not (spec.validation.enabled and spec.validation.compensate):
        return None
    if kin.method in ("burmester-finite", "path-timed") and kin.prb is not None:
        from memsyn_cli.kinematics import compensate_positions as cp

        pp = cp.problem(spec, kin)
        resynth = lambda x: cp.resynthesise(pp, x, spec.synthesis)  # noqa: E731
        pp = dataclasses.replace(pp, probe=cp.prober(spec, kin, resynth, validator))
        return Compensator(pp, cp.checked(spec, resynth), validator)
    p = problem(spec, {"method": kin.method, **kin.report}, kin.prb)
    if p is None:
        return None
    return Compensator(p, lambda x: resynthesise(p, x, spec.mechanism, spec.synthesis), validator)


def record(p: Problem, it: Broyden, kin, scale: float, sweep: float, stop: str) -> Compensation:
    """The run's record; kin is the compensated synthesis drawn, None when the spec's own linkage was kept."""
    if not isinstance(p, Problem):
        return p.record(it, kin, scale, sweep, stop)
    d = np.degrees(p.shifts(it.x)) if kin is not None else np.zeros(len(p.phi))
    return Compensation(scale=scale, sweep_deg=sweep, iterations=max(0, len(it.history) - 1),
                        residual_deg=[float(v) for v in it.history], target_error_deg=it.targets,
                        correction_deg=[float(v) for v in d],
                        pairs_deg=[[math.degrees(f), math.degrees(s) + dd] for f, s, dd in zip(p.phi, p.psi, d)],
                        lengths_um={} if kin is None else {n: float(l.length_um) for n, l in kin.prb.links.items()},
                        K=[] if kin is None else [float(k) for k in kin.report.get("K", kin.report.get("R", []))],
                        jacobian=[[float(v) for v in row] for row in it.J], applied=kin is not None, stop=stop)
