from __future__ import annotations

from typing import Literal

from pydantic import Field

from memsyn_cli.spec.base import Finite, Positive, Strict, Vec2


class Pose(Strict):
    x_um: Finite  # position of the body frame's origin, x
    y_um: Finite  # position of the body frame's origin, y
    angle_deg: Finite  # body angle, counter-clockwise from +x


class PivotRegion(Strict):
    """Where memsyn searches the fixed pivots when the spec gives none (docs/finite-synthesis.md)."""

    center_um: Vec2 | None = None  # default: the centroid of the poses' origins
    radius_um: Positive | None = None  # default: 2 × the poses' extent (the largest distance between two origins)


class BurmesterFiniteSpec(Strict):
    """Rigid-body guidance through 2-5 coupler poses (docs/finite-synthesis.md)."""

    method: Literal["burmester-finite"]  # rigid-body guidance by displacement matrices
    poses: list[Pose] = Field(min_length=2, max_length=5)  # 2 to 5 poses of the guided body
    # free choices for 2-4 poses: moving pivots (circle points, fixed frame, body at pose 1)
    # or fixed pivots (centre points); 5 poses need none. Without them memsyn searches the pivots
    # (2-3 poses: over pivot_region; 4 poses: along the centre-point curve)
    circle_points_um: list[Vec2] | None = Field(None, min_length=1, max_length=6)  # moving pivots, body at pose 1
    center_points_um: list[Vec2] | None = Field(None, min_length=1, max_length=6)  # fixed pivots (4 poses: preferred)
    pivot_region: PivotRegion = PivotRegion()  # where the fixed pivots are searched when none are given
    min_transmission_deg: Positive = Field(30.0, le=90.0)  # candidates below it are ranked down
    max_joint_rotation_deg: Positive | None = None  # optional cap on every joint's rotation over the motion
    max_position_error_um: Positive = 2.0  # the drawn device's guided point may miss each pose by this (validation)
    max_angle_error_deg: Positive = 0.5  # and its body angle by this
