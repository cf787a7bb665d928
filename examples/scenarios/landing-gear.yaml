# The default landing-gear EMA test-bed scenario (docs/scenario-format.md explains every key).
# The test EMA follows a 0.5 Hz, +-30 mm sine about mid-stroke while the load EMA, under force
# control from the load cell, ramps a compressive load to 3 kN in the first second.
name: landing-gear
description: Landing-gear EMA on the virtual test bed, sine position against a 3 kN load
configuration: test-bed        # test-bed | single-actuator | motor-alone
fidelity: full                 # full | reduced
duration: 20                   # s
seed: 1
solver:
  method: rk4                  # rk4 | rk3 | cvode
  step: 1.0e-4                 # s: the current-loop period
logging:
  rate: 1000                   # Hz
  channels: ["*"]              # glob patterns over the channel names
parameters:
  # The sine starts at its lowest point with zero velocity: start the test ram there and the
  # load ram where the load cell is unloaded (test + load positions = 0.10 m).
  test.ram.initial_position: 0.02
  load.ram.initial_position: 0.08
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: ramp, initial: 0, final: 3000, start: 0, end: 1}
