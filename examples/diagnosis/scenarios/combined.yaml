# Three faults at once, switching on and off at different times:
#   winding short (30% of phase a) 5-25 s, bearing wear (6% of torque capacity) 10-30 s,
#   position-sensor (LVDT) bias of 1 mm 15-20 s.
name: diagnosis-combined
description: winding short, bearing wear and LVDT bias overlapping
configuration: test-bed
fidelity: full
duration: 35
seed: 13
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position", "fault.*"]
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: rectangular, low: 2000, high: 7000, period: 4, duty: 0.5}
faults:
  - preset: winding-short
    phase: a
    severity: 0.3
    profile: {shape: step, start: 5, end: 25}
  - preset: bearing-wear
    severity: 0.06
    profile: {shape: step, start: 10, end: 30}
  - preset: position-sensor
    mode: bias
    value: 0.001
    profile: {shape: step, start: 15, end: 20}
