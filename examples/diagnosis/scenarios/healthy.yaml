# Healthy test EMA on the virtual test bed: sine position against a rectangular load.
# Used to calibrate the diagnosis and (with other seeds and --set dispersion) to measure its
# false-alarm rate. Channels: the diagnosis inputs and the truth it is evaluated against.
name: diagnosis-healthy
description: healthy landing-gear EMA, sine position, rectangular load 2 / 7 kN
configuration: test-bed
fidelity: full
duration: 20
seed: 1
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position"]
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: rectangular, low: 2000, high: 7000, period: 4, duty: 0.5}
