# Winding short in phase A of the test EMA (reference study, fig. 14): a mild short (24 % of the
# turns) from 5 s, deteriorating to 60 % from 20 s to 30 s, then slowly recovering by 45 s, under
# a sine position profile and a rectangular load. The drive raises current to compensate for
# the lower torque constant until its current limit is reached; then position deviates.
name: winding-short
description: Phase A winding short, mild then deteriorating and recovering
configuration: test-bed
duration: 50
seed: 4
solver: {method: rk4, step: 1.0e-4}
logging: {rate: 1000}
parameters:
  test.ram.initial_position: 0.02
  load.ram.initial_position: 0.08
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: rectangular, low: 2000, high: 8500, period: 4, duty: 0.5, start: 2}
faults:
  # turns_fraction = 1 - level * 0.6: level 0.4 -> 0.76 (mild), level 1 -> 0.4 (severe)
  - preset: winding-short
    phase: a
    severity: 0.6
    profile:
      shape: piecewise
      points: [[0, 0], [5, 0], [5.001, 0.4], [20, 0.4], [30, 1.0], [45, 0.0]]
