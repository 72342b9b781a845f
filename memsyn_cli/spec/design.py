"""The top-level spec of `memsyn synth`: name, mechanism, synthesis, material, process, hinges, layout."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StrictInt, model_validator

from memsyn_cli.layout.layers import DEFAULT_LAYERS, REQUIRED_LAYERS
from memsyn_cli.spec.base import Name, Positive, Strict
from memsyn_cli.spec.material import MaterialSpec, ProcessSpec
from memsyn_cli.spec.mechanism import Mechanism
from memsyn_cli.spec.actuator import ActuatorSpec
from memsyn_cli.spec.hinge_design import HingeDesignSpec
from memsyn_cli.spec.methods import Synthesis
from memsyn_cli.spec.validation import ValidationSpec
from memsyn_cli.spec.sweep import SweepSpec


class LayerSpec(Strict):
    layer: StrictInt = Field(ge=0, le=65535)  # GDS layer number
    datatype: StrictInt = Field(0, ge=0, le=65535)  # GDS datatype


def _default_layers() -> dict[str, LayerSpec]:
    """The default map (memsyn_cli.layout.layers): device 1/0, anchor 2/0, etch 3/0 (the printing
    layer), release 4/0, marker 10/0, drc 11/0, die 20/0, text 21/0, actuator 30/0, pad 31/0. A spec's `layout.layers`
    replaces it whole; a default layer left out of it is not drawn."""
    return {name: LayerSpec(layer=i.layer, datatype=i.datatype) for name, i in DEFAULT_LAYERS.items()}


class DieSpec(Strict):
    """The die frame around the device: outline, the design name and memsyn version as polygon text, marks."""

    margin_um: Positive = Field(200.0, ge=1.0, le=1e5)  # from the etched trench band to the die edge
    text: bool = True  # the design name and memsyn version, printed (on the etch and text layers)
    text_um: Positive = Field(40.0, ge=1.0, le=1e4)  # text height (shrunk to fit the die width)
    marks: bool = False  # alignment crosses in the four corners, printed
    mark_um: Positive = Field(100.0, ge=1.0, le=1e4)  # cross arm length


class LayoutSpec(Strict):
    scale: Annotated[Positive, Field(ge=1e-3, le=1e4)] | Literal["auto"] = 1.0  # geometric scale of the drawn device vs the PRB linkage
    link_width_um: Positive | None = Field(None, le=1e4)  # default: sized from the hinges
    arc_tolerance_um: Positive = Field(0.01, ge=1e-3, le=10.0)  # max chord deviation when arcs become polygons (>= the 1 nm grid)
    layers: dict[str, LayerSpec] = Field(default_factory=_default_layers)  # name -> GDS layer; needs device, anchor, marker
    die: DieSpec = DieSpec()

    @model_validator(mode="after")
    def _layers(self):
        missing = [n for n in REQUIRED_LAYERS if n not in self.layers]
        if missing:
            raise ValueError(f"layers: {', '.join(missing)} missing from the layer map (it needs "
                             f"{', '.join(REQUIRED_LAYERS)})")
        seen: dict[tuple[int, int], str] = {}
        for name, spec in self.layers.items():
            if (other := seen.setdefault((spec.layer, spec.datatype), name)) != name:
                raise ValueError(f"layers: {other} and {name} are both {spec.layer}/{spec.datatype}; "
                                 "each layer needs its own GDS layer/datatype")
        return self


class DesignSearchSpec(Strict):
    """What the design search optimises, and the ceilings the device must keep (docs/design-loop.md).

    The search ranks the candidates the synthesis leaves free (start angles, branches, pivots, cognates,
    hinge variants) on the drawn, validated device; a larger drawing is its last lever."""

    objective: Literal["area", "torque", "margin"] = "area"  # area: the smallest die (bounding box of the silicon)
    max_die_um: tuple[Positive, Positive] | None = None  # optional ceiling on the drawn silicon's bounding box [x, y]
    max_input_torque_uNum: Positive | None = None  # optional ceiling on the validated input torque
    max_input_force_uN: Positive | None = None  # optional ceiling on the validated input force (force actuation)
    # how many of the synthesis's ranked linkages (best first by their cheap linkage measures) are drawn and
    # validated; each judged at the smallest scale first, the scale raised only after all were judged at it
    candidates: StrictInt = Field(4, ge=1, le=50)


ARC_TOLERANCE_PER_LINE = 10  # the arc tolerance is at most this fraction of the minimum line


class DesignSpec(Strict):
    name: Name  # output folder name: letters, digits, . _ - only
    mechanism: Mechanism  # the PRB topology: fourbar, parallel-platform-3dof or chain
    synthesis: Synthesis  # the synthesis method (`method:`) and its data
    material: str | MaterialSpec = "silicon"  # a preset name (silicon, si100) or the constants
    process: ProcessSpec = ProcessSpec()  # the etch: its depth and minimum trench and line
    hinges: HingeDesignSpec = HingeDesignSpec()  # how joints become curved-beam hinges (all optional)
    layout: LayoutSpec = LayoutSpec()  # scale, link width, arc tolerance and the layer map
    validation: ValidationSpec = ValidationSpec()  # kinetostatic validation of the drawn device
    design: DesignSearchSpec = DesignSearchSpec()  # the design search's objective and ceilings
    actuator: ActuatorSpec = ActuatorSpec()  # what drives the input link (kind none: nothing, as before)
    sweep: SweepSpec | None = None  # variants over spec fields, each its own design (memsyn_cli/sweep.py, docs/ci.md)

    @model_validator(mode="after")
    def _arc_tolerance(self):
        limit = self.process.min_line_um / ARC_TOLERANCE_PER_LINE
        if self.layout.arc_tolerance_um > limit:
            raise ValueError(f"layout.arc_tolerance_um: {self.layout.arc_tolerance_um:g} µm is coarser than "
                             f"{limit:g} µm, a {ARC_TOLERANCE_PER_LINE}th of the minimum line (process.min_line_um): "
                             "chords that far inside the arcs would eat the lines and trenches the mask must keep")
        return self
