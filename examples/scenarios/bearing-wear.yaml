# Bearing wear (reference study): extra friction torque on the test motor as a fraction of the
# motor's torque capacity, growing progressively from 5 s to 25 s up to 10 %.
name: bearing-wear
description: Progressive bearing wear, extra friction up to 10 % of the torque capacity
configuration: test-bed
duration: 30
seed: 5
logging: {rate: 1000}
parameters: {test.ram.initial_position: 0.02, load.ram.initial_position: 0.08}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: constant, value: 2000}
faults:
  - preset: bearing-wear
    severity: 0.10
    profile: {shape: progressive, start: 5, full: 25, exponent: 1}
