# Calibration duty cycle A for the bundled diagnosis calibration (examples/diagnosis/evaluate.sh):
# a slower, wider sine than the evaluation scenarios, started at rest at its lowest point, with
# a rectangular load of another period. None of the evaluation or tour scenarios is used for
# calibration; the start position (0.02 m) differs from duty cycle B's (0.07 m).
name: diagnosis-calibration-a
description: healthy test EMA, sine 0.4 Hz 0.02-0.07 m, rectangular load 1.5 / 6.5 kN
configuration: test-bed
fidelity: full
duration: 20
seed: 101
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position"]
parameters: {test.ram.initial_position: 0.02, load.ram.initial_position: 0.08}
profiles:
  position: {type: sine, offset: 0.045, amplitude: 0.025, frequency: 0.4,
             phase: -1.5707963267948966}
  load: {type: rectangular, low: 1500, high: 6500, period: 5, duty: 0.5}
