"""Spec texts several test files start from (each mutates its own copy)."""


def fourbar_spec(name: str) -> str:
    """The issue's plain four-bar function generator: pairs made from ground 1000, input 300,
    coupler 900, output 700 µm, on DRIE (5 µm trench) so that it draws at scale 1. Lines appended to it
    start at line 10."""
    return f"""name: {name}
mechanism:
  kind: fourbar
  ground_um: 1000
synthesis:
  method: freudenstein
  precision_pairs_deg: [[40, 92.157557], [70, 97.957011], [100, 109.162497]]
process: {{etch: drie, depth_um: 50}}
validation: {{enabled: false}}  # fails kinetostatic validation today (specs/fourbar_function.yaml): until issue 10
"""


def continuum_at(m, drawn, hinges, mat, depth_um: float, state, theta: float):
    """The nonlinear continuum four-bar of a drawn design (memsyn_cli.validation.continuum) with its
    input turned to theta: (body dofs, torque). The beam model's state `state` of model `m` at theta
    is Newton's start only: the continuum finds its own equilibrium."""
    from memsyn_cli.validation import continuum as ct

    fb = ct.fourbar_from(drawn, hinges, mat.E_MPa, mat.nu, depth_um, across=2)
    fb.guess_from(m, state)
    return fb.solve(theta)


def klayout_width_space(gds, layers, min_line: float, min_trench: float, grace: float) -> dict:
    """KLayout's width and space (notch included) on the merged silicon with its default options, and the
    body count: the check a new user tries first (issue 11). `memsyn verify` runs every rule."""
    import klayout.db as kdb

    ly = kdb.Layout()
    ly.read(str(gds))
    region = kdb.Region()
    for top in ly.top_cells():
        for l, d in layers:
            region += kdb.Region(top.begin_shapes_rec(ly.layer(l, d)))
    region = region.merged()
    dbu = ly.dbu
    where = lambda ep: (ep.bbox().center().x * dbu, ep.bbox().center().y * dbu)  # noqa: E731
    w = region.width_check(int(round((min_line - grace) / dbu)))
    s = region.space_check(int(round((min_trench - grace) / dbu)))
    return {"bodies": region.count(), "width": [where(e) for e in w.each()], "space": [where(e) for e in s.each()]}
