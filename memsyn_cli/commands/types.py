"""`memsyn types --dof F --links N [--include-fractionated] [--json] [-o DIR]`: the atlas of chains."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Optional

import typer

from memsyn_cli.commands import error


def register(app: typer.Typer) -> None:
    @app.command("types")
    def types(dof: str = typer.Option(..., "--dof", help="Mobility F of the chains (Grübler), >= 1."),
              links: str = typer.Option(..., "--links", help="Number of links n, ground included (4..12)."),
              include_fractionated: bool = typer.Option(False, "--include-fractionated",
                                                        help="Also list chains that fall apart at one link."),
              as_json: bool = typer.Option(False, "--json", help="Print the atlas as JSON."),
              quiet: bool = typer.Option(False, "-q", "--quiet", help="Print only errors and one summary line."),
              out: Optional[Path] = typer.Option(None, "-o", "--out",
                                                 help="Write DIR/atlas.png (drawing) and DIR/types.json.")):
        """Number and type synthesis: every planar kinematic chain with F DOF and N links."""
        for opt, v in (("--dof", dof), ("--links", links)):
            if not re.fullmatch(r"[+-]?[0-9]{1,6}", v.strip()):
                raise typer.Exit(error(f"{opt}: must be a whole number, not {v!r}"))
        raise typer.Exit(run(int(dof), int(links), include_fractionated, as_json, out, quiet))


def run(dof: int, links: int, include_fractionated: bool, as_json: bool, out: Path | None, quiet: bool = False) -> int:
    import json

    from memsyn_cli.errors import InputError
    from memsyn_cli.export.files import folder_error, write_into
    from memsyn_cli.topology import chains, number
    from memsyn_cli.topology.type_synthesis import report

    if out is not None and (why := folder_error(out)):
        return error(why)
    try:
        atlas = chains.enumerate_chains(dof, links, include_fractionated)
    except InputError as err:
        return error(f"--{err.field}: {err.message}" if err.field else err.message)  # the option it is about
    rep = report(atlas)
    L = atlas.joints - atlas.links + 1
    head = (f"{atlas.dof}-DOF planar kinematic chains with {atlas.links} links "
            f"({atlas.joints} joints, {L} loops): {atlas.count} chains, {rep['mechanisms']} mechanisms "
            f"(distinct ground links)" + (", fractionated included" if include_fractionated else ""))
    if quiet and not as_json:
        typer.echo(head)
    elif as_json:
        typer.echo(json.dumps(rep, indent=1))
    else:
        typer.echo(head)
        for a, c in atlas.assortments:
            typer.echo(f"  {number.Assortment(a).label():<16} {c:6d}")
        shown = atlas.chains[:60]
        for c, cj in zip(shown, rep["chains"]):
            e = " ".join(f"{a}-{b}" for a, b in c.edges)
            tag = " fractionated" if c.fractionated else ""
            typer.echo(f"  {c.id:<12} {number.Assortment(c.assortment).label():<12} "
                       f"grounds {len(cj['grounds'])}{tag}  joints {e}")
        if atlas.count > len(shown):
            typer.echo(f"  ... {atlas.count - len(shown)} more (use --json)")
    if out is not None:
        from memsyn_cli.topology.atlas import draw_atlas

        paths = write_into(out, {"types.json": lambda p: p.write_text(json.dumps(rep, indent=1)),
                                 "atlas.png": lambda p: draw_atlas(atlas, p)})
        if not as_json and not quiet:
            typer.echo("wrote " + " and ".join(map(str, paths)))
    return 0
