"""Which pictures a design's synthesis method draws besides the preview: the method module's
FIGURES ({file name: "module:function"}). Apart from export.files so that the report, which
embeds them, does not import the writers that write it."""

from __future__ import annotations


def method_figures(design) -> dict[str, str]:
    from memsyn_cli.kinematics import METHODS, method_module

    method = design.kinematics.get("method")
    return getattr(method_module(method), "FIGURES", {}) if method in METHODS else {}
