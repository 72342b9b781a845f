"""`memsyn drc DESIGN.json|MASK.gds [-o DIR]`: memsyn's DRC on the polygons as written.

Prints each violation (rule, value, limit, location); with -o writes DIR/drc.gds (a copy of the
layout with a marker per violation on the `drc` layer, 11/0) and DIR/drc.lyrdb (KLayout's marker
database). Exit 0 clean, 1 violations, 2 bad input. A GDS is judged with the default process
(RIE, 50 µm) unless a design.json sits beside it, whose process and layer map it then takes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from memsyn_cli.commands import error

DEFAULT_LAYERS = {"device": (1, 0), "anchor": (2, 0), "etch": (3, 0), "release": (4, 0), "marker": (10, 0)}
DRC_LAYER = (11, 0)


def register(app: typer.Typer) -> None:
    @app.command("drc")
    def drc_cmd(source: Path = typer.Argument(..., help="A design.json written by `memsyn synth`, or a mask.gds."),
                out: Optional[Path] = typer.Option(None, "-o", "--out", help="Write DIR/drc.gds and DIR/drc.lyrdb."),
                quiet: bool = typer.Option(False, "-q", "--quiet", help="Print only the violations.")):
        """Design-rule check of a mask: width, space, notch, acute angles, area, holes, validity,
        vertices, grid, aspect ratio, connectivity."""
        raise typer.Exit(run(source, out, quiet))


def inputs(source: Path):
    """(layers, rules, tagged polygons, layer map, top-cell name) of a design.json or a GDS."""
    from memsyn_cli.design import load
    from memsyn_cli.errors import InputError
    from memsyn_cli.layout import drc
    from memsyn_cli.spec.design import DesignSpec
    from memsyn_cli.spec.material import ProcessSpec

    if source.suffix.lower() == ".gds":
        if not source.is_file():
            raise InputError("no such file", "", str(source))
        beside = source.parent / "design.json"
        spec = DesignSpec.model_validate(load(beside).spec) if beside.is_file() else None
        process = spec.process if spec else ProcessSpec()
        tol = spec.layout.arc_tolerance_um if spec else 0.01
        lmap = {k: (v.layer, v.datatype) for k, v in spec.layout.layers.items()} if spec else dict(DEFAULT_LAYERS)
        try:
            layers = drc.layers_of_gds(source, lmap)
        except Exception as exc:  # gdstk's own message for a file that is no GDS
            raise InputError(f"cannot read as GDSII: {exc}", "", str(source)) from None
        return layers, drc.rules_for(process, tol), {}, lmap, source.stem
    design = load(source)
    if design.layout is None:
        raise InputError("the design has no layout (its checks failed before the mask was drawn)", "layout", str(source))
    spec = DesignSpec.model_validate(design.spec)
    lmap = {k: (v.layer, v.datatype) for k, v in spec.layout.layers.items()}
    return (drc.layers_of_layout(design.layout), drc.rules_for(spec.process, spec.layout.arc_tolerance_um),
            drc.tagged_of_layout(design.layout), lmap, design.name)


def run(source: Path, out: Path | None, quiet: bool) -> int:
    from memsyn_cli.errors import InputError
    from memsyn_cli.export.files import folder_error, write_into
    from memsyn_cli.layout import drc

    if out is not None and (why := folder_error(out)):
        return error(why)
    try:
        layers, rules, tagged, lmap, top = inputs(source)
    except InputError as err:
        return error(err)
    report = drc.check(layers, rules, 1, tagged or None)
    for v in report.violations:
        typer.echo(f"  {v.line()}")
    if not quiet or report.violations:
        typer.echo(f"{source}: {len(report.violations)} violations; {report.bodies} silicon bodies; "
                   f"{report.polygons} polygons, {report.vertices} vertices; rules: min line {rules.min_line_um:g} µm, "
                   f"min trench {rules.min_trench_um:g} µm, grace {rules.grace_um * 1e3:.0f} nm")
    if out is not None:
        from memsyn_cli.export.gds import cell_name

        write_into(out, {"drc.gds": lambda p: drc.write_marked_gds(layers, report, lmap, DRC_LAYER, cell_name(top), p),
                         "drc.lyrdb": lambda p: p.write_text(drc.lyrdb(report, cell_name(top), str(source)), encoding="utf-8")})
        if not quiet:
            typer.echo(f"  wrote {out}/drc.gds, {out}/drc.lyrdb")
    return 0 if report.passed else 1
