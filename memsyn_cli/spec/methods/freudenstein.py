from __future__ import annotations

from typing import Literal

from pydantic import Field, StrictInt, model_validator

from memsyn_cli.spec.base import Finite, Positive, Strict

# A start angle: a number (fixed), [lo, hi] (searched over that interval) or omitted (searched over a full turn).
StartAngle = Finite | tuple[Finite, Finite] | None


class FunctionSpec(Strict):
    """psi = f(phi) through y = expr(x), mapped linearly onto the angle ranges (docs/finite-synthesis.md).

    Give each angle range either whole (`phi_range_deg: [start, end]`) or as a span with a start that
    may be left free or bounded (`phi_span_deg` + `phi_start_deg`): a free start is searched.
    """

    expr: str = Field(max_length=400, description="y as an expression in x: numbers, + - * / **, sin cos tan exp "
                      "log log10 sqrt abs, pi, e")
    x_range: tuple[Finite, Finite] = Field(description="[x_start, x_end] of the function's argument (user units)")
    phi_range_deg: tuple[Finite, Finite] | None = Field(
        None, description="input angle (deg) at x_start and at x_end; or give phi_span_deg (and phi_start_deg)")
    psi_range_deg: tuple[Finite, Finite] | None = Field(
        None, description="output angle (deg) at y(x_start) and at y(x_end); or give psi_span_deg (and psi_start_deg)")
    phi_span_deg: Finite | None = Field(None, description="input swing φ_end − φ_start (deg, signed)")
    psi_span_deg: Finite | None = Field(None, description="output swing ψ_end − ψ_start (deg, signed)")
    phi_start_deg: StartAngle = Field(None, description="input angle at x_start (deg): a number, [lo, hi] to search "
                                      "in, or omitted to search a full turn")
    psi_start_deg: StartAngle = Field(None, description="output angle at y(x_start) (deg): a number, [lo, hi] to "
                                      "search in, or omitted to search a full turn")
    points: StrictInt = Field(3, ge=3, le=50, description="number of precision points (3: exact; more: least squares)")
    spacing: Literal["chebyshev", "uniform"] = Field("chebyshev", description="spacing of the precision points in x")

    @model_validator(mode="after")
    def _ranges(self):
        for ang in ("phi", "psi"):
            rng, span, start = (getattr(self, f"{ang}_{k}_deg") for k in ("range", "span", "start"))
            if rng is not None and (span is not None or start is not None):
                raise ValueError(f"give {ang}_range_deg or {ang}_span_deg (with {ang}_start_deg), not both")
            if rng is None and span is None:
                raise ValueError(f"give {ang}_range_deg: [start, end], or {ang}_span_deg (and optionally "
                                 f"{ang}_start_deg; left out, memsyn searches it)")
            if span == 0:
                raise ValueError(f"{ang}_span_deg must not be 0")
            if isinstance(start, tuple) and not start[0] < start[1]:
                raise ValueError(f"{ang}_start_deg: a search interval [lo, hi] needs lo < hi")
        return self

    @property
    def searched(self) -> bool:
        """True when a start angle is left free or given as an interval (memsyn searches it)."""
        return any(getattr(self, f"{a}_range_deg") is None and not isinstance(getattr(self, f"{a}_start_deg"), float)
                   for a in ("phi", "psi"))


class SearchSpec(Strict):
    """The start-angle search of function generation (used when a start angle is free or an interval)."""

    grid: StrictInt = Field(36, ge=2, le=720, description="nodes per searched start angle (a full turn: "
                            "360°/grid apart; an interval [lo, hi]: grid nodes from lo to hi)")
    keep: StrictInt = Field(5, ge=1, le=50, description="candidates kept in kinematics.candidates, best first")
    max_link_ratio: Positive = Field(20.0, ge=1.0, description="longest / shortest link (the frame included) a "
                                     "candidate may have: a near-infinite link is a slider, not a four-bar")
    grashof: Literal["any", "grashof", "crank"] = Field(
        "any", description="which four-bars qualify: any; Grashof only; or an input crank that turns fully")


class FreudensteinSpec(Strict):
    method: Literal["freudenstein"]  # function generation by Freudenstein's equation
    precision_pairs_deg: list[tuple[Finite, Finite]] | None = Field(
        None, min_length=3, description="(φ_i, ψ_i) precision pairs (deg): 3 exact, more least squares")
    function: FunctionSpec | None = Field(None, description="a function ψ = f(φ) to generate (instead of pairs)")
    branch: Literal["auto", "open", "crossed"] = Field("auto", description="assembly branch through the pairs")
    min_transmission_deg: Positive = Field(30.0, le=90.0, description="four-bar only: smallest allowed "
                                           "transmission angle over the motion (deg)")
    max_joint_rotation_deg: Positive | None = Field(None, description="four-bar only: cap on every joint's "
                                                    "rotation over the motion (deg)")
    max_structural_error_deg: Positive = Field(1.0, description="function generation: limit on the output-angle "
                                               "error over the whole range (deg)")
    search: SearchSpec = Field(SearchSpec(), description="start-angle search (function generation with a free "
                               "or bounded start angle)")

    @model_validator(mode="after")
    def _one_source(self):
        if (self.precision_pairs_deg is None) == (self.function is None):
            raise ValueError("give exactly one of precision_pairs_deg or function")
        return self
