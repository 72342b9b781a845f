"""`memsyn verify DIR`: the mask in DIR (mask.gds + design.json) checked again by KLayout, an
independent DRC engine (the optional `verify` extra: pip install 'memsyn[verify]', klayout, GPL-3),
and compared with memsyn's own DRC: the same width and space rules (KLayout's Euclidian metric,
grace = arc chord tolerance + 1 nm) on the merged device + anchor silicon, and the count of merged
bodies. Exit 0 when both engines find no violation and one body, 1 otherwise, 2 bad input or no
klayout.
"""

from __future__ import annotations

from pathlib import Path

import typer

from memsyn_cli.commands import error


def register(app: typer.Typer) -> None:
    @app.command("verify")
    def verify_cmd(folder: Path = typer.Argument(..., help="A design folder written by `memsyn synth` (mask.gds, design.json).")):
        """Check the mask with KLayout's DRC (optional `verify` extra) and compare with memsyn's."""
        raise typer.Exit(run(folder))


def klayout_check(gds: Path, layers: list[tuple[int, int]], min_line: float, min_trench: float, grace: float) -> dict:
    """KLayout's view of the merged silicon: bodies, width and space (notch included) violations."""
    import klayout.db as kdb

    ly = kdb.Layout()
    ly.read(str(gds))
    top = ly.top_cell()
    region = kdb.Region()
    for l, d in layers:
        region += kdb.Region(top.begin_shapes_rec(ly.layer(l, d)))
    region = region.merged()
    dbu = ly.dbu
    w = region.width_check(int(round((min_line - grace) / dbu)))
    s = region.space_check(int(round((min_trench - grace) / dbu)))
    where = lambda ep: (ep.bbox().center().x * dbu, ep.bbox().center().y * dbu)  # noqa: E731
    return {"bodies": region.count(), "width": [where(e) for e in w.each()], "space": [where(e) for e in s.each()]}


def run(folder: Path) -> int:
    from memsyn_cli.commands.drc import inputs
    from memsyn_cli.errors import InputError
    from memsyn_cli.layout import drc

    try:
        import klayout.db  # noqa: F401
    except ImportError:
        return error("memsyn verify needs KLayout's Python module: pip install 'memsyn[verify]' (klayout, GPL-3)")
    gds = folder / "mask.gds"
    if not gds.is_file() or not (folder / "design.json").is_file():
        return error(f"{folder}: needs mask.gds and design.json (a folder written by `memsyn synth`)")
    try:
        layers, rules, tagged, lmap, *_ = inputs(folder / "design.json")
    except InputError as err:
        return error(err)
    ours = drc.check(layers, rules, 1, tagged or None)
    kl = klayout_check(gds, [lmap[n] for n in drc.SILICON if n in lmap], rules.min_line_um, rules.min_trench_um, rules.grace_um)
    by = lambda *names: [v for v in ours.violations if v.rule in names]  # noqa: E731
    ours_w = by("width") + [v for v in by("acute-angle") if v.detail == "silicon corner"]
    ours_s = by("space", "notch") + [v for v in by("acute-angle") if v.detail == "trench corner"]
    typer.echo(f"{folder}: merged silicon bodies: memsyn {ours.bodies}, KLayout {kl['bodies']}")
    typer.echo(f"  width < {rules.min_line_um:g} µm: memsyn {len(ours_w)} places, KLayout {len(kl['width'])} edge pairs")
    typer.echo(f"  space < {rules.min_trench_um:g} µm: memsyn {len(ours_s)} places, KLayout {len(kl['space'])} edge pairs")
    agree = (ours.bodies == kl["bodies"]) and (not ours_w) == (not kl["width"]) and (not ours_s) == (not kl["space"])
    for x, y in (kl["width"] + kl["space"])[:10]:
        typer.echo(f"  KLayout violation at ({x:.3f}, {y:.3f}) µm")
    clean = kl["bodies"] == 1 and not kl["width"] and not kl["space"] and ours.passed
    typer.echo(f"  {'the two engines agree' if agree else 'the two engines DISAGREE'}; "
               f"{'clean' if clean else 'NOT clean'}")
    return 0 if clean and agree else 1
