"""Spec of `method: burmester-infinitesimal` (seed §4.2, Eqs. (8)-(9), Table 3)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, StrictBool, StrictInt, model_validator

from memsyn_cli.spec.base import Finite, Positive, Strict, Vec2


class FourbarDims(Strict):
    """Link lengths in µm: crank DL, coupler LE, rocker EM, frame DM."""

    crank: Positive  # crank DL
    coupler: Positive  # coupler LE
    rocker: Positive  # rocker EM
    frame: Positive  # frame DM


class SelectSpec(Strict):
    """Which Burmester point to build the device on (at most one key); default: nearest the coupler's midpoint."""

    near_um: Vec2 | None = None  # pick the Burmester point nearest this fixed-frame point
    index: StrictInt | None = Field(None, ge=0)  # or by its index in kinematics.burmester_points
    ball: StrictBool = False  # or the Ball point (on the inflection circle and the cubic: a straight-line generator)

    @model_validator(mode="after")
    def _one(self):  # noqa: D401
        if sum((self.near_um is not None, self.index is not None, bool(self.ball))) > 1:
            raise ValueError("give one of near_um, index, ball")
        return self


class BurmesterInfinitesimalSpec(Strict):
    method: Literal["burmester-infinitesimal"]  # path generation near one crank position (seed §4.2)
    fourbar_um: FourbarDims  # the four-bar's link lengths
    crank_angle_deg: Finite | tuple[Finite, Finite] | None = Field(
        None, description="crank position (deg) where the path is approximated; [lo, hi] or omitted: memsyn scans "
        "that interval (or a full turn) and takes the position with real Burmester points and the best "
        "transmission angle")
    scan_step_deg: Positive = Field(1.0, le=30.0, description="step of the crank-angle scan (deg)")
    assembly: Literal["open", "crossed"] = "open"  # open: E left of the directed line L -> M
    select: SelectSpec | None = None  # which Burmester point becomes B (default: nearest the coupler's midpoint)
    crank_range_deg: Positive = Field(10.0, le=90.0)  # ± crank rotation the device must make (hinge ranges, B's arc)
    arc_tolerance_um: Positive | None = None  # if given: a check that B stays this close to its circle over the range
    max_position_error_um: Positive = 2.0  # the drawn device's B may leave its circle (the Ball point: its line) by this
    max_angle_error_deg: Positive = 0.5  # path generation: no angle target (kept for a uniform budget section)

    @model_validator(mode="after")
    def _interval(self):
        c = self.crank_angle_deg
        if isinstance(c, tuple) and not c[0] < c[1]:
            raise ValueError("crank_angle_deg: a scan interval [lo, hi] needs lo < hi")
        return self
