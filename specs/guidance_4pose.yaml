# Rigid-body guidance through four poses: the centre-point curve (a circular cubic through the six
# poles) and the circle-point curve; the two given fixed pivots are snapped onto the centre-point curve.
# docs/finite-synthesis.md explains every key.
name: guidance_4pose
mechanism: {kind: fourbar}
synthesis:
  method: burmester-finite
  poses:
  - {x_um: 301.320374, y_um: 506.720374, angle_deg: 29.850157}
  - {x_um: 279.087654, y_um: 518.363476, angle_deg: 27.791158}
  - {x_um: 251.968396, y_um: 525.686596, angle_deg: 26.171661}
  - {x_um: 221.217294, y_um: 528.396906, angle_deg: 24.93883}
  center_points_um:
  - [10.0, -6.0]
  - [650.0, 8.0]
# The default budgets (synthesis.max_position_error_um 2, max_angle_error_deg 0.5) are met after compliance
# compensation on DRIE: on RIE's 10 µm trench the 240 µm crank cannot hold the larger hinges the compensated
# linkage asks for (uncompensated RIE: 4.3 µm / 1.08°). docs/finite-synthesis.md, position budgets.
process: {etch: drie, depth_um: 50}
layout:
  scale: auto    # a task of positions: auto keeps the poses as given (scale 1) or fails
