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
