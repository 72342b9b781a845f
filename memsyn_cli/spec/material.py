"""Material and process fields of a spec. Presets are resolved in memsyn_cli.mechanics.materials."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from memsyn_cli.spec.base import Finite, Positive, Strict


class MaterialSpec(Strict):
    """A material given by its constants (E and G in GPa, as specs carry them)."""

    E_GPa: Positive = Field(169.0, ge=1e-3)  # Young's modulus
    nu: Finite = Field(0.22, ge=0.0, lt=0.5)  # Poisson's ratio
    G_GPa: Positive | None = Field(None, ge=1e-3)  # default: E / (2 (1 + nu))
    strain_limit: Positive = Field(0.005, ge=1e-6, lt=0.05)  # largest allowed bending strain (0.005 = 0.5 %)
    strain_limit_source: str = "design allowable 0.5 % (≈0.85 GPa), conservative against DRIE Si strengths of 1.2–4.6 GPa (Chen, Ayón, Spearing, MRS 1998)"
    crystal: Literal["isotropic", "si100"] = "isotropic"  # isotropic, or (100) silicon (E by direction)
    flat_deg: Finite = 0.0  # in-plane angle of the wafer flat (a <110> direction) from the layout's +x


class ProcessSpec(Strict):
    """Etch process. The minimum trench is depth / aspect ratio (DESIGN.md §5)."""

    etch: Literal["rie", "drie", "soi"] = "rie"  # rie, drie or soi: sets the default aspect ratio
    depth_um: Positive = Field(50.0, ge=1e-3, le=1e4)  # etch depth (the device thickness)
    aspect_ratio: Positive | None = Field(None, ge=0.1, le=1000.0)  # default: rie 5, drie 10, soi 10
    min_trench_um: Positive | None = Field(None, ge=1e-3, le=1e4)  # default: depth / aspect ratio
    min_line_um: Positive = Field(3.0, ge=1e-3, le=1e4)  # narrowest silicon line (beam) the lithography and etch keep
    # SOI release (etch: soi): depth_um is the device layer the etch goes through
    box_um: Positive = Field(2.0, ge=0.05, le=100.0)  # buried oxide under the device layer
    undercut_um: Positive = Field(8.0, ge=0.1, le=1000.0)  # lateral HF undercut of the release etch
    release_hole_um: Positive | None = Field(None, ge=1e-3, le=1e3)  # square release hole side; default: the min trench
    anchor_margin_um: Positive = Field(10.0, ge=0.0, le=1e4)  # oxide an anchor keeps after the undercut, across

    @model_validator(mode="after")
    def _consistent(self):
        if self.min_trench_um is not None and self.aspect_ratio is not None:
            raise ValueError("give min_trench_um or aspect_ratio, not both")
        return self

    @property
    def hole_um(self) -> float:
        return self.release_hole_um or self.trench_um

    @property
    def hole_pitch_um(self) -> float:
        """Square holes on a square grid: the farthest silicon from every hole is web/√2 away (the
        middle of the web cross), so a web of √2·u (a hair less) releases in an undercut u."""
        return self.hole_um + 2 ** 0.5 * self.undercut_um * 0.98

    @property
    def trench_um(self) -> float:
        if self.min_trench_um is not None:
            return self.min_trench_um
        ratio = self.aspect_ratio or {"rie": 5.0, "drie": 10.0, "soi": 10.0}[self.etch]
        return self.depth_um / ratio
