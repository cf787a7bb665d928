# Jam (ball-return seizure): a 20 kN Coulomb force at the nut from 6 s, above what the motor can
# deliver at its current limit, so the ram stops and the drive saturates.
name: jam
description: Ball-screw jam at 6 s
configuration: test-bed
duration: 10
seed: 7
logging: {rate: 1000}
parameters: {test.ram.initial_position: 0.02, load.ram.initial_position: 0.08}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: constant, value: 1000}
faults:
  - preset: jam
    force: 20000
    profile: {shape: step, start: 6}
