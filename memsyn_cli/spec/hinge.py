"""The spec of `memsyn hinge`: one curved-beam flexural hinge to analyse (seed §2.1).

The beam is clamped at its start (s = 0) and loaded at its free end (s = L) by a ladder of end
couples M_k = k·max/steps (k = 1..steps), optionally with an end force that grows with them.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import Field, StrictBool, StrictInt, field_validator, model_validator

from memsyn_cli.spec.base import Finite, Name, Positive, Strict, Vec2
from memsyn_cli.spec.material import MaterialSpec, ProcessSpec

# One width: constant; two: linear taper start -> end; more: piecewise linear at equal steps of s.
Length = Annotated[Positive, Field(ge=1e-3)]  # at least the 1 nm grid
WidthUm = Union[Length, Annotated[list[Length], Field(min_length=2, max_length=1000)]]


def _distinct(points: list) -> list:
    for i in range(1, len(points)):
        if math.hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1]) <= 1e-9:
            raise ValueError(f"points {i - 1} and {i} coincide")
    return points


class ArcBeamSpec(Strict):
    """Circular arc about center_um from start_deg (clamped end) to start_deg + sweep_deg (free end)."""

    shape: Literal["arc"]  # a circular-arc beam
    center_um: Vec2 = (0.0, 0.0)  # arc centre
    radius_um: Length  # arc radius of the centreline
    start_deg: Finite = -90.0  # angle of the beam's start end about the centre
    sweep_deg: Finite = Field(180.0, ge=-360.0, le=360.0)  # > 0: counter-clockwise
    width_um: WidthUm  # beam width (in-plane)

    @field_validator("sweep_deg")
    @classmethod
    def _nonzero(cls, v):
        if abs(v) < 0.1:
            raise ValueError("sweep must be at least 0.1° either way")
        return v

    @model_validator(mode="after")
    def _thin(self):
        widest = max(self.width_um) if isinstance(self.width_um, list) else self.width_um
        if widest >= self.radius_um:
            raise ValueError(f"width_um: {widest:g} µm must be less than radius_um ({self.radius_um:g} µm): "
                             "a curved beam is thin against its radius")
        return self


class StraightBeamSpec(Strict):
    """Straight segment from start_um (clamped) to end_um (free)."""

    shape: Literal["straight"]  # a straight beam
    start_um: Vec2 = (0.0, 0.0)  # start end of the centreline
    end_um: Vec2  # other end of the centreline
    width_um: WidthUm  # beam width (in-plane)

    @model_validator(mode="after")
    def _length(self):
        _distinct([self.start_um, self.end_um])
        return self


class PolylineBeamSpec(Strict):
    """Straight segments through points_um, clamped at the first point."""

    shape: Literal["polyline"]  # a polyline centreline
    points_um: list[Vec2] = Field(min_length=2, max_length=10000)  # centreline vertices
    width_um: WidthUm  # beam width (in-plane)

    _check = field_validator("points_um")(_distinct)


class SplineBeamSpec(Strict):
    """Natural cubic spline (C2) through points_um, clamped at the first point."""

    shape: Literal["spline"]  # a cubic-spline centreline through the points
    points_um: list[Vec2] = Field(min_length=3, max_length=10000)  # points the centreline passes through
    width_um: WidthUm  # beam width (in-plane)

    _check = field_validator("points_um")(_distinct)


BeamShape = Annotated[Union[ArcBeamSpec, StraightBeamSpec, PolylineBeamSpec, SplineBeamSpec],
                      Field(discriminator="shape")]


class MomentLadder(Strict):
    """End couples M_k = k·max/steps, k = 1..steps (the seed iterates 20 times). µN·µm; > 0 turns CCW."""

    max: Finite  # largest end couple of the ladder [µN·µm]
    steps: StrictInt = Field(20, ge=1, le=1000)  # steps of the ladder

    @field_validator("max")
    @classmethod
    def _nonzero(cls, v):
        if v == 0:
            raise ValueError("the largest couple must be non-zero")
        return v


class AnalysisSpec(Strict):
    moments_uNum: MomentLadder  # the ladder of end couples (seed Fig. 2)
    force_uN: Vec2 = (0.0, 0.0)  # end force at the last step (dead load at L), grows with the ladder
    axial: StrictBool = True  # N/EA term of seed Eqs. (2)-(3)
    shear: StrictBool = True  # χT/GA term of seed Eqs. (2)-(3)
    elements: StrictInt = Field(64, ge=2, le=4000)  # co-rotational FE elements
    nodes: StrictInt = Field(64, ge=4, le=20000)  # Gauss nodes of the beam integrals
    required_rotation_deg: Positive | None = Field(None, lt=180.0)  # ± range to check; default: the ladder's largest


class HingeSpec(Strict):
    name: Name  # output name: letters, digits, . _ - only
    material: str | MaterialSpec = "silicon"  # a preset name (silicon, si100) or the constants
    process: ProcessSpec = ProcessSpec()  # the etch (checks the beam against its minimum line)
    beam: BeamShape  # the beam: arc, straight, polyline or spline
    shear_factor: Positive = 1.2  # χ of seed Eqs. (2)-(3); 1.2 for a rectangular section
    analysis: AnalysisSpec  # what to compute: the couple ladder, forces, terms, discretisation
