# Reference behaviour "power loss" (reference study, fig. 13): gain 0 on the test motor's
# command (the inverter's phase-voltage command) from 8 s to 12 s, during a sine position
# profile with a steady load ramp. With zero command voltage the inverter ties the three motor
# terminals together, so the back-EMF of the back-driven motor still drives phase currents.
name: power-loss
description: Loss of motor power during a sine position profile with a steady load ramp
configuration: test-bed
duration: 20
seed: 3
solver: {method: rk4, step: 1.0e-4}
logging: {rate: 1000}
parameters:
  test.ram.initial_position: 0.03
  load.ram.initial_position: 0.07
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.25, phase: -1.5707963267948966}
  load: {type: ramp, initial: 500, final: 4500, start: 0, end: 20}
faults:
  - preset: power-loss
    profile: {shape: step, start: 8, end: 12}
