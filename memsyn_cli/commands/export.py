"""`memsyn export DESIGN.json --dxf --gds --png`: re-export from a saved design, no re-synthesis."""

from __future__ import annotations

from pathlib import Path

import typer

from memsyn_cli.commands import error


def export_design(path: Path, dxf: bool, gds: bool, png: bool, dxf_version: str, out: Path | None,
                  report: bool = False, oas: bool = False, svg: bool = False, model: bool = False) -> int:
    from memsyn_cli.design import load
    from memsyn_cli.errors import InputError
    from memsyn_cli.export.dxf import VERSIONS
    from memsyn_cli.export.files import folder_error, write_files

    if dxf_version not in VERSIONS:
        return error(f"--dxf-version: choose one of {', '.join(VERSIONS)}")
    try:
        design = load(path)
    except InputError as err:
        return error(err)
    chosen = (("dxf", dxf), ("gds", gds), ("oas", oas), ("svg", svg), ("png", png), ("gif", report), ("html", report),
              ("model", model))
    formats = [f for f, on in chosen if on] or ["dxf", "gds", "oas", "svg", "png"]
    if model and design.validation is None:
        return error(f"{path}: the design has no validation; model.json is what the validation measured "
                     "(run `memsyn validate` on it first)", 1)
    masks = set(formats) & {"dxf", "gds", "oas", "svg"}
    if design.layout is None and masks:
        return error(f"{path}: the design has no layout (its hinges did not fit); nothing to export as a mask", 1)
    if design.layout is not None and (why := _unfit(design.layout, masks)):
        return error(f"{path}: {why[0]}", why[1])
    folder = out or path.parent
    if (why := folder_error(folder)):
        return error(why)
    try:
        paths = write_files(design, folder, formats, dxf_version)
    except InputError as err:  # beyond GDSII's range (nothing written), or an output that cannot be written
        return error(err if err.file else err.located(str(path), None))
    for p in paths:
        typer.echo(f"wrote {p}")
    return 0


def _unfit(layout, masks: set) -> tuple[str, int] | None:
    """Why a saved layout cannot be exported, with the exit code: for a GDS, beyond its coordinate range
    (bad input, 2); or, when a mask is asked for, polygons that fail synth's own `layout-valid` check (a
    hand-edited design.json: gdstk would write a self-intersecting polygon silently; a failed check, 1).
    (A layout past memsyn's size limits is refused as it is read: design.load.)"""
    from memsyn_cli.export.files import gds_range_error
    from memsyn_cli.layout.build import validity

    if "gds" in masks and (err := gds_range_error(layout)):
        return str(err), 2
    if masks and not (valid := validity(layout)).passed:
        return f"{valid.name}: {valid.detail}; no mask written", 1
    return None
