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
