"""`memsyn drc DESIGN.json|MASK.gds [-o DIR]`: memsyn's DRC on the polygons as written.

Prints each violation (rule, value, limit, location); with -o writes DIR/drc.gds (a copy of the
layout with a marker per violation on the `drc` layer, 11/0) and DIR/drc.lyrdb (KLayout's marker
database). Exit 0 clean, 1 violations, 2 bad input.

A GDS is judged with the process, layer map and arc tolerance of, first found: `--spec SPEC.yaml`,
the design.json beside it, the manifest.json beside it (memsyn writes both; the manifest records
the process and the layer map), else the default process (RIE, 50 µm deep). `--etch`, `--depth`,
`--min-line`, `--min-trench`, `--aspect-ratio` and `--undercut` then override single process
fields. On SOI the release checks run too (`release-free`, `anchor-survives`, on the written
polygons). The hinge connectivity rule needs the polygons' tags, which only a design.json holds.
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
                quiet: bool = typer.Option(False, "-q", "--quiet", help="Print only the violations."),
                spec: Optional[Path] = typer.Option(None, "--spec", help="A GDS's process, layer map and arc tolerance "
                                                    "from this spec (default: design.json or manifest.json beside it)."),
                etch: Optional[str] = typer.Option(None, "--etch", help="Process override: rie, drie or soi."),
                depth: Optional[float] = typer.Option(None, "--depth", help="Process override: etch depth (µm)."),
                min_line: Optional[float] = typer.Option(None, "--min-line", help="Process override: minimum line (µm)."),
                min_trench: Optional[float] = typer.Option(None, "--min-trench", help="Process override: minimum trench (µm)."),
                aspect_ratio: Optional[float] = typer.Option(None, "--aspect-ratio", help="Process override: depth / trench."),
                undercut: Optional[float] = typer.Option(None, "--undercut", help="Process override: SOI HF undercut (µm).")):
        """Design-rule check of a mask: width, space, notch, acute angles, area, holes, validity,
        vertices, grid, aspect ratio, connectivity; on SOI, release and anchors."""
        over = {"etch": etch, "depth_um": depth, "min_line_um": min_line, "min_trench_um": min_trench,
                "aspect_ratio": aspect_ratio, "undercut_um": undercut}
        raise typer.Exit(run(source, out, quiet, spec, {k: v for k, v in over.items() if v is not None}))


def _context(source: Path, spec_path: Path | None):
    """(process fields, layer map, arc tolerance, where they came from) for a GDS."""
    import json

    from memsyn_cli.design import load
    from memsyn_cli.errors import InputError
    from memsyn_cli.spec.design import DesignSpec, LayoutSpec
    from memsyn_cli.spec.loader import load as load_spec

    if spec_path is not None:
        spec, _ = load_spec(spec_path, DesignSpec)
        return spec.process.model_dump(), _lmap(spec), spec.layout.arc_tolerance_um, str(spec_path)
    beside = source.parent / "design.json"
    if beside.is_file():
        spec = load(beside).design_spec(str(beside))
        return spec.process.model_dump(), _lmap(spec), spec.layout.arc_tolerance_um, str(beside)
    manifest = source.parent / "manifest.json"
    if manifest.is_file():
        try:
            m = json.loads(manifest.read_text(encoding="utf-8"))
            process = {k: v for k, v in m["process"].items() if k != "trench_um"}  # trench_um: derived
            lmap = {k: (int(v["layer"]), int(v["datatype"])) for k, v in m["layers"].items()}
            tol = float(m.get("arc_tolerance_um") or LayoutSpec().arc_tolerance_um)
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            raise InputError(f"not a memsyn manifest ({type(exc).__name__}: {exc})", "", str(manifest)) from None
        return process, lmap, tol, str(manifest)
    return {}, dict(DEFAULT_LAYERS), LayoutSpec().arc_tolerance_um, "the default process"


def _lmap(spec) -> dict:
    return {k: (v.layer, v.datatype) for k, v in spec.layout.layers.items()}


def inputs(source: Path, spec_path: Path | None = None, override: dict | None = None):
    """(layers, rules, tagged polygons, layer map, top-cell name, process, where the process came
    from) of a design.json or a GDS."""
    from pydantic import ValidationError

    from memsyn_cli.design import load
    from memsyn_cli.errors import InputError
    from memsyn_cli.layout import drc
    from memsyn_cli.spec.material import ProcessSpec

    if source.suffix.lower() == ".gds":
        if not source.is_file():
            raise InputError("no such file", "", str(source))
        fields, lmap, tol, origin = _context(source, spec_path)
        layers = None
    else:
        design = load(source)
        if design.layout is None:
            raise InputError("the design has no layout (its checks failed before the mask was drawn)", "layout", str(source))
        spec = design.design_spec(str(source))
        fields, lmap, tol, origin = spec.process.model_dump(), _lmap(spec), spec.layout.arc_tolerance_um, str(source)
        layers, top = drc.layers_of_layout(design.layout), design.name  # (within the limits: design.load)
        tagged = drc.tagged_of_layout(design.layout)
    if override:
        if "min_trench_um" in override:
            fields.pop("aspect_ratio", None)
        if "aspect_ratio" in override:
            fields.pop("min_trench_um", None)
        origin += " with " + ", ".join(f"{k}={v}" for k, v in override.items())
    try:
        process = ProcessSpec.model_validate({**fields, **(override or {})})
    except ValidationError as exc:
        e = exc.errors(include_url=False)[0]
        field = ".".join(map(str, e["loc"])) or "process"
        raise InputError(e["msg"].removeprefix("Value error, "), f"process.{field}", origin) from None
    if layers is None:
        try:
            layers = drc.layers_of_gds(source, lmap)
        except InputError as err:  # beyond memsyn's limits once expanded
            raise err.located(str(source), None) from None
        except Exception as exc:  # gdstk's own message for a file that is no GDS
            raise InputError(f"cannot read as GDSII: {exc}", "", str(source)) from None
        tagged, top = {}, source.stem
    if not any(layers.get(name) for name in drc.SILICON):
        on = ", ".join(f"{name} {lmap[name][0]}/{lmap[name][1]}" for name in drc.SILICON if name in lmap)
        raise InputError(f"nothing to judge: no polygon on the silicon layers ({on}; layer map from {origin})", "",
                         str(source))
    return layers, drc.rules_for(process, tol), tagged, lmap, top, process, origin


def run(source: Path, out: Path | None, quiet: bool, spec: Path | None = None, override: dict | None = None) -> int:
    from memsyn_cli.errors import InputError
    from memsyn_cli.export.files import folder_error, write_into
    from memsyn_cli.layout import drc

    if out is not None and (why := folder_error(out)):
        return error(why)
    try:
        layers, rules, tagged, lmap, top, process, origin = inputs(source, spec, override)
    except InputError as err:
        return error(err)
    # a design.json is judged as the writers will write it (a boundary split at 4000 vertices), a GDS as it is
    report = drc.check(layers, rules, drc.bodies_expected(tagged), tagged or None, written=source.suffix.lower() != ".gds")
    released = []
    if process.etch == "soi":
        from memsyn_cli.layout import release

        released = release.written_checks(layers, process, report.silicon)  # the DRC's merged silicon
    for v in report.violations:
        typer.echo(f"  {v.line()}")
    for c in released:
        if not c.passed:
            typer.echo(f"  {c.name}: {c.detail}")
    failed = bool(report.violations) or any(not c.passed for c in released)
    if not quiet or failed:
        typer.echo(f"{source}: {len(report.violations)} violations; {report.bodies} silicon bodies; "
                   f"{report.polygons} polygons, {report.vertices} vertices; rules: min line {rules.min_line_um:g} µm, "
                   f"min trench {rules.min_trench_um:g} µm, grace {rules.grace_um * 1e3:.0f} nm")
        typer.echo(f"  process {process.etch}, {rules.depth_um:g} µm deep, {rules.max_aspect:g}:1 (from {origin})"
                   + ("; release: " + ", ".join(f"{c.name} {'ok' if c.passed else 'FAILED'}" for c in released)
                      if released else "")
                   + ("" if tagged else "; hinge connectivity not checked (needs the tags of a design.json)"))
    if out is not None:
        from memsyn_cli.export.gds import cell_name

        write_into(out, {"drc.gds": lambda p: drc.write_marked_gds(layers, report, lmap, DRC_LAYER, cell_name(top), p),
                         "drc.lyrdb": lambda p: p.write_text(drc.lyrdb(report, cell_name(top), str(source)), encoding="utf-8")})
        if not quiet:
            typer.echo(f"  wrote {out}/drc.gds, {out}/drc.lyrdb")
    return 1 if failed else 0
