from __future__ import annotations

from typing import Literal

from pydantic import Field

from memsyn_cli.spec.base import Finite, Positive, Strict, Vec2


class TimedPoint(Strict):
    x_um: Finite  # path point, x
    y_um: Finite  # path point, y
    crank_deg: Finite  # crank rotation from the first point


class PathTimedSpec(Strict):
    """Path generation with prescribed timing, through displacement matrices (docs/finite-synthesis.md)."""

    method: Literal["path-timed"]  # path generation with prescribed timing
    points: list[TimedPoint] = Field(min_length=3, max_length=5)  # 3-5 timed coupler-point positions
    crank_pivot_um: Vec2 | None = None  # 3 points: exact; 4 points: snapped onto its curve; 5: not used
    rocker_pivot_um: Vec2 | None = None  # 3 points: exact; 4 points: snapped onto the centre-point curve
    min_transmission_deg: Positive = Field(30.0, le=90.0)  # smallest allowed transmission angle over the motion
    max_joint_rotation_deg: Positive | None = None  # optional cap on every joint's rotation over the motion
