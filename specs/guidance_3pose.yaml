# Rigid-body guidance through three poses with no pivots given: memsyn searches the fixed pivots (issue 18).
# Each centre point on a round-coordinate lattice over the pivot region gives its circle point exactly
# (a 2x2 linear solve of the displacement-matrix equations); the dyads are paired into four-bars and
# ranked by their linkage measures. On the default process (RIE, 50 µm deep). docs/finite-synthesis.md.
name: guidance_3pose
mechanism: {kind: fourbar}
synthesis:
  method: burmester-finite
  poses:
  - {x_um: 301.320374, y_um: 506.720374, angle_deg: 29.850157}
  - {x_um: 251.968396, y_um: 525.686596, angle_deg: 26.171661}
  - {x_um: 188.029686, y_um: 526.312896, angle_deg: 24.052132}
  pivot_region: {radius_um: 700}   # where the fixed pivots may go: within 700 µm of the poses' centroid
layout:
  scale: auto    # a task of positions: auto keeps the poses as given (scale 1) or fails
