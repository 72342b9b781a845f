"""The typed result of the kinetostatic validation: design.json's `validation` block.

The contract keys of issue 9 are the first fields of `Validation` and of `HingeValidation`;
`curves` and `shapes` carry the per-step numbers for validation.png and for other tools.
"""

from __future__ import annotations

from typing import Any

from pydantic import Field

from memsyn_cli.checks import Check
from memsyn_cli.spec.base import Strict

METHOD = "corotational-frame"  # co-rotational beam elements per hinge beam, rigid links, ground clamped


class Contact(Strict):
    step: int  # index into curves (first step, marching out from the drawn configuration, where a gap closes)
    joint: str
    input_deg: float  # the primary input's rotation there, from the drawn configuration
    # with bearing pins (validation-gap): where the two bodies meet there (drawn frame, moved; a point of their overlap)
    xy_um: tuple[float, float] | None = None


class HingeValidation(Strict):
    joint: str
    rotation_deg_range: tuple[float, float]  # the device's relative rotation of the hinge's links, min and max
    peak_strain: float  # max over the steps and the beam of |N|/EA + |M| (w/2)/EI
    center_drift_um_max: float | None  # finite-rotation pole of the relative motion vs the PRB joint (see docs)
    prb_rotation_deg_range: tuple[float, float]
    min_gap_um: float  # gap between the moved bodies the hinge joins (validation/gaps.py); negative: overlap depth
    joint_separation_um_max: float  # largest |pin centre − socket centre| (the joint pulled apart)
    peak_step: int  # where the peak strain is
    # hinges.contact bearing (memsyn_cli.validation.contact): the largest resultant of the socket's forces on the pin,
    # the pin's surface sliding on the socket's from the drawn configuration out (the farther of the two
    # directions), and where it bears at that force (socket link's frame; an arc end's angle on its end)
    contact_force_uN_max: float | None = None
    sliding_um: float | None = None
    bearing_angle_deg: float | None = None
    strain_along_beam: list[float] = Field(default_factory=list)  # per element at peak_step, from the beam's start
    beam_s_um: list[float] = Field(default_factory=list)  # arc length of each element's midpoint

    # -- issue 20, range and gaps (validation/analysis.py's owner adds fields below this line) --
    min_gap_step: int | None = None  # the step of min_gap_um (the moved bodies' polygons: validation/gaps.py)

    # -- issue 20, root strain (validation/roots.py's owner adds fields below this line) --
    # the continuum's strain concentration at the drawn beam roots (memsyn_cli.validation.roots): peak_strain includes it
    root_factor: float | None = None



class Validation(Strict):
    method: str = METHOD
    actuation: str  # torque | rotation | force
    steps: int  # equilibrium states solved (the drawn configuration included)
    function_error_deg_max: float | None = None  # device output vs the PRB linkage (function generators)
    target_error_deg_max: float | None = None  # device vs the spec's function / precision pairs / pose angles
    target_error_um_max: float | None = None  # device vs the spec's points (path and guidance)
    path_error_um_max: float | None = None  # guided point, device vs PRB (path, guidance, platform)
    pose_angle_error_deg_max: float | None = None  # guided link's angle, device vs PRB
    input_torque_uNum_max: float | None = None
    input_force_uN_max: float | None = None
    torque_ratio_to_prb: tuple[float, float] | None = None  # device actuator load / Σ kⱼ θⱼ ∂θⱼ/∂u, min and max
    peak_strain_max: float
    strain_limit: float
    min_gap_um: float
    contact: Contact | None = None
    hinges: list[HingeValidation]
    converged: bool  # every step of the range reached equilibrium
    inputs: list[str]  # the joints (or actuator) driven
    input_range_deg: tuple[float, float]  # primary input's range solved (motion × margin, as far as the PRB assembles)
    motion_range_deg: tuple[float, float]  # the synthesis's motion (where targets and contact are judged)
    budget: dict[str, float] = Field(default_factory=dict)  # the spec's limits the checks used
    curves: dict[str, Any] = Field(default_factory=dict)  # per-step series (see docs/validation.md)
    shapes: dict[str, Any] = Field(default_factory=dict)  # deformed device at the extreme steps

    # -- issue 20, range, motion and gaps (validation/analysis.py's owner adds fields below this line) --
    # which input range each figure covers: {figure: {range_deg: [lo, hi] of the primary input from the drawn
    # configuration, covers: what that range is (the spec's whole x range, the motion × margin, ...)}}
    ranges: dict[str, Any] = Field(default_factory=dict)
    # where and when min_gap_um is: {joint | bodies, gap_um, step, input_deg, xy_um, measure: polygons | concentric circles}
    min_gap_at: dict[str, Any] | None = None

    # -- issue 20, etch corners (validation/corners.py's owner adds fields below this line) --
    class EtchCorner(Strict):
        """The device validated as the etch leaves it at one corner (memsyn_cli.validation.corners, docs/etch.md)."""

        bias_um: float  # lateral loss per edge at this corner (the nominal bias ± the tolerance)
        delta_um: float  # more taken from each edge than nominal (−tol, 0, +tol)
        target_error_deg_max: float | None = None
        target_error_um_max: float | None = None
        function_error_deg_max: float | None = None
        peak_strain_max: float = 0.0
        min_gap_um: float = 0.0
        input_torque_uNum_max: float | None = None
        input_force_uN_max: float | None = None
        converged: bool = True
        passed: bool = True  # every validation check (converged, target, strain, contact) at this corner
        failed: list[str] = Field(default_factory=list)  # the checks this corner fails

    corners: list[EtchCorner] = Field(default_factory=list)  # low, nominal, high etch corner (empty: not judged)

    # -- issue 20, root strain, link compliance, out of plane (their owner adds fields below this line) --
    class LinkCompliance(Strict):  # one link's bending compliance against its hinges' (validation/links.py)
        link: str
        compliance_ratio: float  # the link's end-moment bending compliance × its stiffest hinge's rotational stiffness
        where: str  # the hinges it spans and its narrowest section
        compliance_rad_per_uNum: float  # ∫ ds / E I(s) along the link's centreline between those hinges
        narrowest_um: float  # the narrowest in-plane section along it
        hinge: str  # the stiffest hinge on the link

    class BodyOutOfPlane(Strict):  # one released link out of the plane (validation/out_of_plane.py)
        link: str
        z_stiffness_uN_per_um: float  # force at its centroid / z there (tilts free, other links free)
        tilt_stiffness_uNum_per_rad: tuple[float, float]  # principal tilt stiffnesses at its centroid (z free)
        sag_um_1g: float  # its largest z-deflection under 1 g (over its polygons' vertices)
        sag_um_shock: float  # under validation.shock_g

    class OutOfPlane(Strict):
        shock_g: float
        bodies: list["Validation.BodyOutOfPlane"]
        sag_um_1g: float
        sag_um_shock: float
        bending_strain_1g: float  # the beams' largest out-of-plane bending strain under 1 g
        shear_strain_1g: float  # their largest torsion shear strain under 1 g
        strain_shock: float  # max of bending strain + shear strain / 2 (a principal-strain bound) under the shock
        where: str  # the hinge where that is
        gap_to_handle_um: float | None = None  # SOI: process.box_um, judged by out-of-plane-gap

    links: list[LinkCompliance] = Field(default_factory=list)
    out_of_plane: OutOfPlane | None = None

    checks: list[Check] = Field(default_factory=list, exclude=True)  # also in design.json checks[]
