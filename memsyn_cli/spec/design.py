"""The top-level spec of `memsyn synth`: name, mechanism, synthesis, material, process, hinges, layout."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StrictInt, model_validator

from memsyn_cli.spec.base import Name, Positive, Strict
from memsyn_cli.spec.material import MaterialSpec, ProcessSpec
from memsyn_cli.spec.mechanism import Mechanism
from memsyn_cli.spec.methods import Synthesis
from memsyn_cli.spec.validation import ValidationSpec


class HingeDesignSpec(Strict):
    """How each revolute joint becomes a curved-beam flexural hinge (all optional: sized automatically)."""

    sweep_deg: Positive = Field(180.0, ge=10.0, le=300.0)  # sweep of the circular-arc beam
    width_um: Positive | None = Field(None, le=1e4)  # beam width; default: process min line
    radius_um: Positive | None = Field(None, le=1e5)  # beam radius; default: the smallest that fits the features
    gap_um: Positive | None = Field(None, le=1e4)  # clearance of the conjugate profiles; default: process min trench
    range_margin: Positive = Field(1.25, ge=1.0, le=10.0)  # required range = margin x the largest rotation the motion asks
    max_drift_fraction: Positive = 0.05  # allowed drift of the finite-rotation pole, as a fraction of the shorter link


class LayerSpec(Strict):
    layer: StrictInt = Field(ge=0, le=65535)
    datatype: StrictInt = Field(0, ge=0, le=65535)


def _default_layers() -> dict[str, LayerSpec]:
    return {"device": LayerSpec(layer=1), "anchor": LayerSpec(layer=2), "marker": LayerSpec(layer=10)}


REQUIRED_LAYERS = ("device", "anchor", "marker")


class LayoutSpec(Strict):
    scale: Annotated[Positive, Field(ge=1e-3, le=1e4)] | Literal["auto"] = 1.0  # geometric scale of the drawn device vs the PRB linkage
    link_width_um: Positive | None = Field(None, le=1e4)  # default: sized from the hinges
    arc_tolerance_um: Positive = Field(0.01, ge=1e-3, le=10.0)  # max chord deviation when arcs become polygons (>= the 1 nm grid)
    layers: dict[str, LayerSpec] = Field(default_factory=_default_layers)

    @model_validator(mode="after")
    def _layers(self):
        missing = [n for n in REQUIRED_LAYERS if n not in self.layers]
        if missing:
            raise ValueError(f"layers: {', '.join(missing)} missing from the layer map (it needs "
                             f"{', '.join(REQUIRED_LAYERS)})")
        return self


class DesignSpec(Strict):
    name: Name
    mechanism: Mechanism
    synthesis: Synthesis
    material: str | MaterialSpec = "silicon"
    process: ProcessSpec = ProcessSpec()
    hinges: HingeDesignSpec = HingeDesignSpec()
    layout: LayoutSpec = LayoutSpec()
    validation: ValidationSpec = ValidationSpec()  # kinetostatic validation of the drawn device
