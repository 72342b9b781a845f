"""`memsyn synth SPEC... -o DIR`: each spec on its own; the exit code is the worst of them."""

from __future__ import annotations

from pathlib import Path

import typer

from memsyn_cli.commands import error
from memsyn_cli.errors import InputError


def summary(design, folder: Path | None) -> str:
    k = design.kinematics
    lines = [f"{design.name}: {k.get('method')} on {design.topology.kind} (F = {design.topology.mobility})"]
    if design.prb is not None:
        real = {n: l.length_um for n, l in design.prb.links.items()}
        lines.append("  PRB links (µm): " + ", ".join(f"{n} {v:.3f}" for n, v in real.items()))
    for key in ("branch", "precision_error_deg_max", "structural_error_deg_max", "count"):
        if key in k:
            v = k[key]
            lines.append(f"  {key}: {v:.3g}" if isinstance(v, float) else f"  {key}: {v}")
    sel = k.get("selected_point")
    if isinstance(sel, dict) and {"xy_um", "center_um", "radius_um"} <= set(sel):
        (x, y), (cx, cy) = sel["xy_um"], sel["center_um"]
        lines.append(f"  selected point {sel.get('name', '')} ({x:.2f}, {y:.2f}) µm: circle R {sel['radius_um']:.1f} µm "
                     f"about ({cx:.1f}, {cy:.1f}) µm")
    if design.hinges:
        lines.append(f"  drawn at scale {design.scale:g}; {len(design.hinges)} hinges, R "
                     f"{min(h.beam.radius_um for h in design.hinges):.1f}-{max(h.beam.radius_um for h in design.hinges):.1f} µm")
    if design.scale_note:
        lines.append(f"  {design.scale_note}")
    failed = [c for c in design.checks if not c.passed]
    lines.append(f"  checks: {len(design.checks) - len(failed)} passed, {len(failed)} failed")
    for c in failed:
        lines.append(f"    FAILED {c.name}" + (f" [{c.location}]" if c.location else "") + f": {c.detail}")
    if folder is not None:
        lines.append(f"  wrote {folder}/")
    return "\n".join(lines)


def synth_one(path: Path, out: Path, formats, quiet: bool, seen: dict[str, Path]) -> int:
    """One spec; `seen` maps the names this run has written to their specs (two specs, one folder: refused)."""
    from pydantic import ValidationError

    from memsyn_cli.errors import degenerate
    from memsyn_cli.export.files import write_design_folder
    from memsyn_cli.pipeline import run
    from memsyn_cli.spec.design import DesignSpec
    from memsyn_cli.spec.loader import line_of, load

    lines = {}
    try:
        spec, lines = load(path, DesignSpec)
        if spec.name in seen:
            raise InputError(f"{spec.name!r} is also the name of {seen[spec.name]} in this run: both would write "
                             f"{out / spec.name}/", "name")
        seen[spec.name] = path
        try:
            design = run(spec)
        except ValidationError as exc:
            raise degenerate(exc) from None
    except InputError as err:
        if not err.file:
            err = err.located(str(path), line_of(lines, err.field) if err.field else None)
        return error(err)
    folder = write_design_folder(design, out, formats)
    if not quiet or not design.passed:
        typer.echo(summary(design, folder))
    return 0 if design.passed else 1


def synth_many(paths, out: Path, formats, quiet: bool) -> int:
    from memsyn_cli.export.files import FORMATS, folder_error

    bad = [f for f in formats if f not in FORMATS]
    if bad:
        return error(f"--formats: unknown output {bad[0]!r}; choose from {', '.join(FORMATS)}")
    if (why := folder_error(out)):
        return error(why)
    seen: dict[str, Path] = {}
    return max([synth_one(Path(p), out, formats, quiet, seen) for p in paths])
