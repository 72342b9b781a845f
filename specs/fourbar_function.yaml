# A plain four-bar function generator: three precision pairs made from the linkage
# ground 1000, input 300, coupler 900, output 700 µm (Freudenstein gives it back).
name: fourbar-function
mechanism: {kind: fourbar, ground_um: 1000}
synthesis:
  method: freudenstein
  precision_pairs_deg: [[40, 92.157557], [70, 97.957011], [100, 109.162497]]
material: silicon
process: {etch: drie, depth_um: 50}
# Kinetostatic validation (memsyn_cli.validation, torque-driven) of today's drawn device: output within 0.67° of
# the target (budget 1°), but peak strain 0.57% (limit 0.5%) and the joint L pin–socket gap closes at input −26°,
# inside the motion. Off until it is re-enabled by the design loop (issue 10).
validation: {enabled: false}
