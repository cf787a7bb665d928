# Magnet demagnetization: the flux (and so ke and the torque constant of every phase) falls by
# 30 % over 5 s to 25 s; the drive compensates with more current.
name: demagnetization
description: Progressive magnet demagnetization to 70 % flux
configuration: test-bed
duration: 30
seed: 9
logging: {rate: 1000}
parameters: {test.ram.initial_position: 0.02, load.ram.initial_position: 0.08}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: constant, value: 3000}
faults:
  - preset: demagnetization
    severity: 0.3
    profile: {shape: ramp, start: 5, full: 25}
