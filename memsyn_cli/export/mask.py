"""The mask files of a design, for the all-or-none writer (memsyn_cli.export.files):
mask.gds, mask.oas, mask.dxf, mask.svg, mask.lyp and, last, manifest.json with their hashes."""

from __future__ import annotations

MASK_FORMATS = ("gds", "oas", "dxf", "svg")


def writers(design, formats, dxf_version: str = "R2010") -> dict:
    """name -> write(path) for the mask files; the .lyp comes with any mask format."""
    from memsyn_cli.export import dxf, gds, lyp, svg

    layout, w = design.layout, {}
    if layout is None:
        return w
    if "dxf" in formats:
        w["mask.dxf"] = lambda p: dxf.write(layout, p, dxf_version)
    if "gds" in formats:
        w["mask.gds"] = lambda p: gds.write(layout, design.name, p)
    if "oas" in formats:
        w["mask.oas"] = lambda p: gds.write_oas(layout, design.name, p)
    if "svg" in formats:
        w["mask.svg"] = lambda p: svg.write(layout, p, design.name)
    if w:
        w["mask.lyp"] = lambda p: lyp.write(layout, p)
    return w


def manifest_writer(design, names, formats, dxf_version: str = "R2010") -> dict:
    """manifest.json, to be written after every file in `names` (the writer goes in that order)."""
    from memsyn_cli.export import manifest

    if design.layout is None or not set(formats) & set(MASK_FORMATS):
        return {}
    names = list(names)
    return {manifest.NAME: lambda p: manifest.write(design, p, names, dxf_version)}
