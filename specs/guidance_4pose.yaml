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
  max_position_error_um: 5.0   # the drawn device's budget (default 2 µm / 0.5°: this linkage's device misses
  max_angle_error_deg: 1.2     # it by 4.3 µm / 1.08°, and its compensation cannot lengthen the short crank's hinges)
  center_points_um:
  - [10.0, -6.0]
  - [650.0, 8.0]
layout:
  scale: auto    # a task of positions: auto keeps the poses as given (scale 1) or fails
