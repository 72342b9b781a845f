"""The `hinges:` section of a design spec: how each revolute joint becomes a flexural hinge."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from memsyn_cli.spec.base import Positive, Strict


class HingeDesignSpec(Strict):
    """How each revolute joint becomes a curved-beam flexural hinge (all optional: sized automatically)."""

    sweep_deg: Positive = Field(180.0, ge=10.0, le=300.0)  # sweep of the circular-arc beam
    width_um: Positive | None = Field(None, le=1e4)  # beam width; default: process min line
    radius_um: Positive | None = Field(None, le=1e5)  # beam radius; default: the smallest that fits the features
    gap_um: Positive | None = Field(None, le=1e4)  # clearance of the conjugate profiles; default: process min trench
    range_margin: Positive = Field(1.25, ge=1.0, le=10.0)  # required range = margin x the largest rotation the motion asks
    max_drift_fraction: Positive = 0.05  # allowed drift of the finite-rotation pole, as a fraction of the shorter link
    type: Literal["arc", "multi-beam", "auto"] = "auto"  # the hinge type; auto: the design search chooses per joint
    # the type of named joints, over `type` (e.g. {L: multi-beam}); multi-beam: a remote-centre pair of leaves
    joint_types: dict[str, Literal["arc", "multi-beam"]] = Field(default_factory=dict)
    contact: Literal["forbidden", "bearing"] = "forbidden"  # bearing: the pin may bear on its socket (seed §2.1)
    friction: float = Field(0.3, ge=0.0, le=2.0)  # Coulomb friction of a bearing pin on its socket
