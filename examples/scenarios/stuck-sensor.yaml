# Stuck sensor: the test EMA's phase B current sensor freezes at its value from 4 s to 8 s and
# the load cell reading intermittently freezes from 10 s (0.2 s out of every second).
name: stuck-sensor
description: Stuck phase-current sensor, then an intermittently stuck load cell
configuration: test-bed
duration: 14
seed: 10
logging: {rate: 1000}
parameters: {test.ram.initial_position: 0.02, load.ram.initial_position: 0.08}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: constant, value: 2000}
faults:
  - preset: stuck-sensor
    signal: test.sensor.phase_b_current
    profile: {shape: step, start: 4, end: 8}
  - preset: stuck-sensor
    signal: bed.sensor.load_cell
    profile: {shape: intermittent, start: 10, period: 1.0, duty: 0.2}
