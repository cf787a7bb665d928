# A single actuator against a prescribed external force (no load EMA): chirp position command
# against a 2 kN constant compressive force.
name: single-actuator
description: Test EMA alone against a prescribed 2 kN force, chirp 0.2 -> 2 Hz
configuration: single-actuator
duration: 10
seed: 12
logging: {rate: 1000}
profiles:
  position: {type: chirp, offset: 0.05, amplitude: 0.01, f0: 0.2, f1: 2.0, sweep_time: 10}
  load: {type: constant, value: 2000}
