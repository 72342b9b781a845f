"""The `memsyn` command: thin. Parse, call the pipeline, print, exit 0 / 1 (failed checks) / 2 (bad input
or an unwritable output) / 3 (an internal error: a bug; `memsyn --debug ...` prints its traceback).

Heavy modules (numpy, shapely, matplotlib, the pipeline) are imported inside commands, so that
`memsyn --help` stays light.
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from memsyn_cli import __version__
from memsyn_cli.commands import drc as drc_command
from memsyn_cli.commands import hinge as hinge_command
from memsyn_cli.commands import types as types_command
from memsyn_cli.commands import validate as validate_command
from memsyn_cli.commands import verify as verify_command
from memsyn_cli.errors import INTERRUPTED as _INTERRUPTED
from memsyn_cli.errors import Terminated

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False, rich_markup_mode=None,
                  help="memsyn: from a YAML motion spec to a PRB linkage, flexural hinges and an RIE photomask.")


def _version(value: bool):
    if value:
        typer.echo(f"memsyn {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(ctx: typer.Context,
          version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit."),
          debug: bool = typer.Option(False, "--debug", help="On an internal error (a bug), print its traceback.")):
    ctx.obj = {"debug": debug}


def _debug(ctx) -> bool:
    root = ctx.find_root()
    return bool((root.obj or {}).get("debug"))


@app.command()
def synth(ctx: typer.Context,
          specs: List[Path] = typer.Argument(..., help="Spec files (YAML) and folders (their *.yaml/*.yml, recursively)."),
          out: Path = typer.Option(Path("out"), "-o", "--out", help="Output folder; each design goes to OUT/<name>/."),
          formats: str = typer.Option("json,dxf,gds,oas,svg,png", "--formats",
                                      help="Comma-separated outputs to write: json, dxf, gds, oas, svg (mask.svg), "
                                           "png (the pictures, motion.gif and report.html), html (report.html), "
                                           "gif (motion.gif)."),
          quiet: bool = typer.Option(False, "-q", "--quiet", help="Print only errors, failed checks and the tally line."),
          jobs: Optional[int] = typer.Option(None, "-j", "--jobs", help="Worker processes (default: the CPU count; 1 = in this process)."),
          junit: Optional[Path] = typer.Option(None, "--junit", help="Write a JUnit XML report (one testcase per spec)."),
          summary: Optional[Path] = typer.Option(None, "--summary", help="Write a JSON summary of the run."),
          force: bool = typer.Option(False, "--force", help="Rerun specs that are unchanged since their last output."),
          scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Run on a Dask cluster: its ADDRESS, or `local`.")):
    """Synthesise each spec and write design.json, the masks (mask.gds/.oas/.dxf/.svg/.lyp, manifest.json) and preview.png."""
    from memsyn_cli.commands.synth import synth_many

    raise typer.Exit(synth_many(specs, out, formats.split(","), quiet, jobs, junit, summary, force, scheduler,
                                _debug(ctx)))


@app.command()
def export(design: Path = typer.Argument(..., help="A design.json written by `memsyn synth`."),
           dxf: bool = typer.Option(False, "--dxf", help="Write mask.dxf (R2010, µm)."),
           gds: bool = typer.Option(False, "--gds", help="Write mask.gds (1 µm unit, 1 nm grid)."),
           png: bool = typer.Option(False, "--png", help="Write preview.png."),
           report: bool = typer.Option(False, "--report", help="Write report.html (self-contained) and motion.gif."),
           oas: bool = typer.Option(False, "--oas", help="Write mask.oas (OASIS, 1 nm grid)."),
           svg: bool = typer.Option(False, "--svg", help="Write mask.svg (a picture of the mask)."),
           model: bool = typer.Option(False, "--model", help="Write model.json (load over the motion, effective "
                                      "stiffness and inertia, modes, actuator gain)."),
           dxf_version: str = typer.Option("R2010", "--dxf-version", help="R2010 (default) or R12."),
           out: Optional[Path] = typer.Option(None, "-o", "--out", help="Output folder (default: beside DESIGN.json).")):
    """Re-export masks and previews from a saved design, without re-synthesis."""
    from memsyn_cli.commands.export import export_design

    raise typer.Exit(export_design(design, dxf, gds, png, dxf_version, out, report, oas=oas, svg=svg, model=model))


@app.command()
def schema(kind: str = typer.Argument("design", help="design (the `synth` spec) or hinge (the `hinge` spec).")):
    """Print the JSON Schema of a spec."""
    from memsyn_cli.commands.schema import SCHEMAS
    from memsyn_cli.cache import schema_text

    if kind not in SCHEMAS:
        typer.echo(f"error: unknown schema {kind!r}; choose one of {', '.join(SCHEMAS)}", err=True)
        raise typer.Exit(2)
    typer.echo(schema_text(kind), nl=False)


# Commands whose bodies live in their own modules (those import only typer at the top).
hinge_command.register(app)
types_command.register(app)
validate_command.register(app)
drc_command.register(app)
verify_command.register(app)


def main() -> None:
    import os
    import signal
    import sys
    import warnings

    # Numerical edge cases are judged by the checks and the input bounds; NumPy's own warnings
    # would only add lines to the one-line messages.
    warnings.simplefilter("ignore", RuntimeWarning)
    got: list[int] = []  # the signal that ended the run: typer turns any KeyboardInterrupt into 130

    def terminated(signum, frame):
        got.append(signum)
        raise Terminated

    signal.signal(signal.SIGTERM, terminated)
    interrupted = lambda: 128 + signal.SIGTERM if got else 130  # noqa: E731
    debug = "--debug" in sys.argv[1:] or bool(os.environ.get("MEMSYN_DEBUG"))
    try:
        rv = app(standalone_mode=False)
    except KeyboardInterrupt:
        typer.echo(_INTERRUPTED, err=True)
        sys.exit(interrupted())
    except Exception as exc:  # click's usage errors: one line, exit 2
        from memsyn_cli.errors import INTERNAL, InputError, internal_message

        if type(exc).__name__ == "Abort":  # click's Ctrl-C (or our SIGTERM, which it wraps)
            typer.echo(_INTERRUPTED, err=True)
            sys.exit(interrupted())
        if isinstance(exc, InputError):  # an output that cannot be written, or input a command did not catch
            typer.echo(f"error: {exc}", err=True)
            sys.exit(2)
        if not hasattr(exc, "format_message"):  # a bug: one line, its own code, the traceback on request
            if debug:
                import traceback

                traceback.print_exc()
            typer.echo(f"error: {internal_message(exc)}", err=True)
            sys.exit(INTERNAL)
        if type(exc).__name__ == "NoArgsIsHelpError":  # typer vendors click: match by name, not a private import
            typer.echo(exc.ctx.get_help())
            sys.exit(0)
        cmd = getattr(getattr(exc, "ctx", None), "command_path", "memsyn")
        typer.echo(f"error: {exc.format_message()} (see `{cmd} --help`)", err=True)
        sys.exit(getattr(exc, "exit_code", 2))
    if rv == 130:  # typer turns Ctrl-C / SIGTERM (KeyboardInterrupt, after every cleanup ran) into exit 130
        typer.echo(_INTERRUPTED, err=True)
        rv = interrupted()
    sys.exit(rv if isinstance(rv, int) else 0)
