# Rigid-body guidance through five coupler poses: every real Burmester pair, exactly.
# The poses were made by the crank-rocker D=(0,0), M=(660,0), a=240, b=600, c=500 µm (coupler point (300, 180) µm
# in the L-E frame), so its two dyads are among the pairs found.
# docs/finite-synthesis.md explains every key.
name: guidance_5pose
mechanism: {kind: fourbar}
synthesis:
  method: burmester-finite
  poses:
  - {x_um: 301.320374, y_um: 506.720374, angle_deg: 29.850157}
  - {x_um: 279.087654, y_um: 518.363476, angle_deg: 27.791158}
  - {x_um: 251.968396, y_um: 525.686596, angle_deg: 26.171661}
  - {x_um: 221.217294, y_um: 528.396906, angle_deg: 24.93883}
  - {x_um: 188.029686, y_um: 526.312896, angle_deg: 24.052132}
# The default budgets (synthesis.max_position_error_um 2, max_angle_error_deg 0.5) are met after compliance
# compensation on DRIE: on RIE's 10 µm trench the 240 µm crank cannot hold the larger hinges the compensated
# linkage asks for (uncompensated RIE: 4.3 µm / 1.08°). docs/finite-synthesis.md, position budgets.
process: {etch: drie, depth_um: 50}
layout:
  scale: auto    # a task of positions: auto keeps the poses as given (scale 1) or fails
