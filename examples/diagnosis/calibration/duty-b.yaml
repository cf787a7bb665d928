# Calibration duty cycle B for the bundled diagnosis calibration (examples/diagnosis/evaluate.sh):
# a faster, narrower sine started at rest at its highest point (0.07 m), with a rectangular load
# of another period and levels than duty cycle A and the evaluation scenarios.
name: diagnosis-calibration-b
description: healthy test EMA, sine 0.6 Hz 0.04-0.07 m, rectangular load 2.5 / 7.5 kN
configuration: test-bed
fidelity: full
duration: 20
seed: 102
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position"]
parameters: {test.ram.initial_position: 0.07, load.ram.initial_position: 0.03}
profiles:
  position: {type: sine, offset: 0.055, amplitude: 0.015, frequency: 0.6,
             phase: 1.5707963267948966}
  load: {type: rectangular, low: 2500, high: 7500, period: 3, duty: 0.5}
