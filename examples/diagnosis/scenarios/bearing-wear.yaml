# Bearing wear at several levels: extra friction torque of 2%, 5%, 10% and 15% of the motor's
# torque capacity, each held for 8 s.
name: diagnosis-bearing-wear
description: bearing wear stepping through 2, 5, 10, 15 % of torque capacity
configuration: test-bed
fidelity: full
duration: 40
seed: 12
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position", "fault.*"]
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: rectangular, low: 2000, high: 7000, period: 4, duty: 0.5}
faults:
  - preset: bearing-wear
    severity: 0.15
    profile:
      shape: piecewise
      points: [[0, 0], [4, 0], [4, 0.13333], [12, 0.13333], [12, 0.33333], [20, 0.33333],
               [20, 0.66667], [28, 0.66667], [28, 1], [36, 1]]
