# Function generation: a four-bar whose output angle follows log10 of its input over x in [1, 10].
# Three Chebyshev precision points (exact Freudenstein); the structural error over the whole range
# is reported as kinematics.structural_error_deg_max. The start angles are left free: the search
# (72 × 72 nodes, an exact Freudenstein solution at each) keeps linkages whose transmission angle stays
# above the limit over the whole range × hinges.range_margin (the range the validation solves).
# docs/finite-synthesis.md explains every key.
name: function_log10
mechanism:
  kind: fourbar
  ground_um: 200
synthesis:
  method: freudenstein
  function:
    expr: log10(x)
    x_range: [1, 10]
    phi_span_deg: 40          # input swing; the start angle searched over a full turn
    psi_span_deg: 10          # output swing; the start angle searched over a full turn
    points: 3
    spacing: chebyshev
  search: {grid: 72, keep: 5}
layout:
  scale: auto
design:
  max_die_um: [2600, 2600]  # the die it must fit: the search never draws a candidate beyond it
  candidates: 2             # the two best linkages the screen keeps are drawn (5 of 9 cross): the same design as
                            # with the default 4 (linkage #6 at 5x), in half the CPU time (53 s against 102 s)
