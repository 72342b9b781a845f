from __future__ import annotations

from typing import Literal

from pydantic import Field

from memsyn_cli.spec.base import Finite, Positive, Strict, Vec2
from memsyn_cli.spec.methods.burmester_finite import PivotRegion


class TimedPoint(Strict):
    x_um: Finite  # path point, x
    y_um: Finite  # path point, y
    crank_deg: Finite  # crank rotation from the first point


class PathTimedSpec(Strict):
    """Path generation with prescribed timing, through displacement matrices (docs/finite-synthesis.md)."""

    method: Literal["path-timed"]  # path generation with prescribed timing
    points: list[TimedPoint] = Field(min_length=3, max_length=5)  # 3-5 timed coupler-point positions
    # the pivots: 3 points: exact; 4 points: snapped onto their curves (a preference); 5: not used.
    # Omitted (3-4 points): memsyn searches them (3: over pivot_region; 4: along their curves)
    crank_pivot_um: Vec2 | None = None
    rocker_pivot_um: Vec2 | None = None
    pivot_region: PivotRegion = PivotRegion()  # where free pivots are searched (default: 2 × the points' extent)
    min_transmission_deg: Positive = Field(30.0, le=90.0)  # smallest allowed transmission angle over the motion
    max_joint_rotation_deg: Positive | None = None  # optional cap on every joint's rotation over the motion
    max_position_error_um: Positive = 2.0  # the drawn device's coupler point may miss each point by this (validation)
    max_angle_error_deg: Positive = 0.5  # timed path: no angle target (kept for a uniform budget section)
