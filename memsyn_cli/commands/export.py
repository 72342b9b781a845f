"""`memsyn export DESIGN.json --dxf --gds --png`: re-export from a saved design, no re-synthesis."""

from __future__ import annotations

from pathlib import Path

import typer

from memsyn_cli.commands import error


def export_design(path: Path, dxf: bool, gds: bool, png: bool, dxf_version: str, out: Path | None,
                  report: bool = False, oas: bool = False, svg: bool = False) -> int:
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
    chosen = (("dxf", dxf), ("gds", gds), ("oas", oas), ("svg", svg), ("png", png), ("gif", report), ("html", report))
    formats = [f for f, on in chosen if on] or ["dxf", "gds", "oas", "svg", "png"]
    if design.layout is None and set(formats) & {"dxf", "gds", "oas", "svg"}:
        return error(f"{path}: the design has no layout (its hinges did not fit); nothing to export as a mask", 1)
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

