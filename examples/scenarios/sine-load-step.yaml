# Reference behaviour "sine load step" (reference study, fig. 12): a sine position profile with
# a step increase of the load at t = 20 s. Position is tracked throughout; the phase current
# steps in proportion to the load; winding and surface temperatures rise faster after the step.
name: sine-load-step
description: Sine position profile with a load step from 1.5 kN to 5 kN at 20 s
configuration: test-bed
duration: 40
seed: 2
solver: {method: rk4, step: 1.0e-4}
logging: {rate: 1000}
parameters:
  test.ram.initial_position: 0.02
  load.ram.initial_position: 0.08
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: step, initial: 1500, final: 5000, time: 20}
