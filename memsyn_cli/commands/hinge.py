"""`memsyn hinge SPEC... [--json] [-o DIR]`: analyse curved-beam flexural hinges (seed §2.1)."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from memsyn_cli.commands import error


def register(app: typer.Typer) -> None:
    @app.command("hinge")
    def hinge(ctx: typer.Context,
              specs: List[Path] = typer.Argument(..., help="Hinge spec files (YAML) and folders; see `memsyn schema hinge`."),
              as_json: bool = typer.Option(False, "--json", help="Print the report(s) as JSON (a list for several specs)."),
              out: Optional[Path] = typer.Option(None, "-o", "--out",
                                                 help="Write OUT/<name>/hinge.json and hinge.png (default without --json: out/)."),
              quiet: bool = typer.Option(False, "-q", "--quiet", help="Print only errors, failed checks and the tally line."),
              jobs: Optional[int] = typer.Option(None, "-j", "--jobs", help="Worker processes (default: the CPU count; 1 = in this process)."),
              junit: Optional[Path] = typer.Option(None, "--junit", help="Write a JUnit XML report (one testcase per spec)."),
              force: bool = typer.Option(False, "--force", help="Rerun specs that are unchanged since their last output.")):
        """Analyse hinges: stiffness, compliance, centre of elastic weights, finite rotation poles, strain."""
        root = ctx.find_root()
        raise typer.Exit(run(specs, as_json, out, quiet, jobs, junit, force, bool((root.obj or {}).get("debug"))))


COLUMNS = (("k (µN·µm/rad)", "stiffness_uNum_per_rad"), ("allowable (°)", "allowable_rotation_deg"),
           ("peak strain", "peak_strain_at_required"), ("drift (µm)", "drift_at_required_um"))


def prepare(path: Path, group: str, index: int, write: bool):
    from memsyn_cli import batch
    from memsyn_cli.errors import InputError
    from memsyn_cli.spec.hinge import HingeSpec
    from memsyn_cli.spec.loader import load

    try:
        spec, lines = load(path, HingeSpec)
    except InputError as err:
        return batch.Prepared(error=batch.Result(index, path.stem, str(path), group, "invalid", 2, message=str(err)))
    options = {"files": write}
    return batch.Prepared([batch.Task(index, "hinge", spec.name, str(path), group, spec, lines, options,
                                      batch.input_hash("hinge", spec, options))])


def work(task):
    """One hinge: the analysis, its table, and (when writing) hinge.json and hinge.png as bytes."""
    from memsyn_cli import batch
    from memsyn_cli.export.files import render
    from memsyn_cli.mechanics import materials
    from memsyn_cli.mechanics.report import analyse, beam_from_spec

    spec = task.spec
    rep = analyse(spec)
    files = None
    if task.options["files"]:
        from memsyn_cli.mechanics.plot import hinge_figure

        beam = beam_from_spec(spec.beam, materials.resolve(spec.material), spec.process.depth_um, spec.analysis.nodes)
        files = render({
            "hinge.json": (rep.model_dump_json(indent=2) + "\n").encode(),
            "hinge.png": lambda p: hinge_figure(beam, rep, p, elements=spec.analysis.elements, shear=spec.analysis.shear,
                                                shear_factor=spec.shear_factor)})
    failed = [f"{c.name}: {c.detail}" for c in rep.checks if not c.passed]
    figures = {"stiffness_uNum_per_rad": rep.rotational_stiffness_uNum_per_rad,
               "allowable_rotation_deg": rep.allowable_rotation_deg, "peak_strain_at_required": rep.peak_strain_at_required,
               "drift_at_required_um": rep.drift_at_required_um, "length_um": rep.length_um}
    return batch.Outcome(code=1 if failed else 0, files=files, figures=figures, failed_checks=failed, text=table(rep),
                         report=rep.model_dump(mode="json"))


def run(specs: list[Path], as_json: bool, out: Path | None, quiet: bool = False, jobs: int | None = None,
        junit: Path | None = None, force: bool = False, debug: bool = False) -> int:
    import json

    from memsyn_cli import batch
    from memsyn_cli.errors import InputError
    from memsyn_cli.export.files import folder_error

    folder = out if out is not None else (None if as_json else Path("out"))
    if folder is not None and (why := folder_error(folder)):
        return error(why)
    if jobs is not None and jobs < 1:
        return error("--jobs: must be at least 1")
    # --json prints the reports and nothing else on stdout (it is for programs)
    opts = batch.Options(out=folder, jobs=jobs or batch.default_jobs(), quiet=quiet or as_json, junit=junit,
                         force=force or as_json, debug=debug, columns=COLUMNS, what="hinges", suite="memsyn hinge")
    try:
        import contextlib
        import io

        with contextlib.redirect_stdout(io.StringIO()) if as_json else contextlib.nullcontext():
            code, results = batch.run("hinge", specs, opts, lambda p, g, i: prepare(p, g, i, folder is not None))
    except InputError as err:
        return error(err)
    if as_json:
        data = [r.report for r in results if r.report is not None]
        if data:
            typer.echo(json.dumps(data[0] if len(data) == 1 and len(results) == 1 else data, indent=2))
    return code


def _p(p) -> str:  # a coordinate that rounds to zero prints as 0.000, whatever the sign of the solver's round-off
    return "      —      " if p is None else f"({round(p[0], 3) + 0.0:8.3f}, {round(p[1], 3) + 0.0:8.3f})"


def table(rep) -> str:
    C = rep.center_of_elastic_weights_um
    m = rep.material
    lines = [
        f"hinge {rep.name}: {rep.beam_shape} beam, L = {rep.length_um:.4g} µm, width {rep.width_min_um:.4g}"
        + (f"–{rep.width_max_um:.4g}" if rep.width_max_um > rep.width_min_um else "") + f" µm, depth {rep.depth_um:.4g} µm",
        f"  material {m.name} ({m.crystal}): E {m.E_min_GPa:.4g}–{m.E_max_GPa:.4g} GPa along the beam, "
        f"strain limit {m.strain_limit:.3g}",
        f"  centre of elastic weights C = ({C[0]:.4f}, {C[1]:.4f}) µm",
        f"  rotational stiffness k = {rep.rotational_stiffness_uNum_per_rad:.6g} µN·µm/rad",
        f"  allowable rotation ±{rep.allowable_rotation_deg:.4g}° ; at ±{rep.required_rotation_deg:.4g}°: "
        f"peak strain {rep.peak_strain_at_required:.4g}, pole drift {rep.drift_at_required_um:.4g} µm",
        "  force antipoles: along x " + _p(rep.force_antipoles_um.get("x")) + ", along y " + _p(rep.force_antipoles_um.get("y")),
        "  rotation centres under those forces (axial and shear on): along x "
        + _p(rep.force_rotation_centres_um.get("x")) + ", along y " + _p(rep.force_rotation_centres_um.get("y")),
        "",
        "    M (µN·µm)   rot (°)   linear pole (µm)       exact pole (µm)        FE pole (µm)          drift (µm)  strain",
    ]
    for s in rep.poles:
        drift = "     —" if s.drift_um is None else f"{s.drift_um:9.4f}"
        lines.append(f"  {s.moment_uNum:11.5g} {s.rotation_deg:9.4f}   {_p(s.linear_pole_um)}   {_p(s.nonlinear_pole_um)}   "
                     f"{_p(s.corotational_pole_um)}  {drift}  {s.peak_strain:.4g}")
    lines.append("")
    for c in rep.checks:
        lines.append(f"  [{'ok' if c.passed else 'FAIL'}] {c.name}: {c.detail}")
    return "\n".join(lines)
