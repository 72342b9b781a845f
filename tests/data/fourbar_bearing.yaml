# A four-bar function generator whose pins bear on their sockets inside the motion (hinges.contact: bearing;
# tests/test_bearing.py). The linkage of specs/fourbar_function.yaml (ground 1000, input 300, coupler 900,
# output 700 µm: Freudenstein gives it back from these pairs), drawn at its 70° pair and turned -5..+8° about it.
# Why each value:
# - shallow 60° arcs, 4 µm wide: a shallow arc is soft across its chord, so the joint forces move each pin along
#   the arc's axis, onto the socket's concave profile (a semicircle's pins drift toward the window the pin arm
#   turns in, where no profile is drawn: docs/validation.md "Bearing pins");
# - DRIE 50 µm at 20:1: a 2.5 µm minimum trench, so the clearance (2.7 µm: that trench at the low etch corner)
#   is smaller than the pins' drift at L and M;
# - the motion off-centre (-5..+8°): L's pin, whose bearing point slides along its profile as the joint turns,
#   stays on the profile over the motion (it reaches the profile's end only in the range margin).
# Every check of the kinetostatic validation passes; `memsyn synth` still fails modal-ratio (the soft 519 µm arcs
# put the first parasitic mode at 2.1x the mechanism mode, limit 3x): a test device for the bearing, not an example.
name: fourbar-bearing
mechanism: {kind: fourbar, ground_um: 1000}
synthesis:
  method: freudenstein
  precision_pairs_deg: [[65, 96.491964], [70, 97.957011], [78, 100.598717]]
material: silicon
process: {etch: drie, depth_um: 50, aspect_ratio: 20}
hinges: {type: arc, sweep_deg: 60, width_um: 4, contact: bearing, friction: 0.3}
layout: {scale: 1}
