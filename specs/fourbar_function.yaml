# A plain four-bar function generator: three precision pairs made from the linkage
# ground 1000, input 300, coupler 900, output 700 µm (Freudenstein gives it back).
name: fourbar-function
mechanism: {kind: fourbar, ground_um: 1000}
synthesis:
  method: freudenstein
  precision_pairs_deg: [[40, 92.157557], [70, 97.957011], [100, 109.162497]]
material: silicon
process: {etch: drie, depth_um: 50}
layout: {scale: auto}   # function generation: angles survive a scale, so the design loop may grow the device
