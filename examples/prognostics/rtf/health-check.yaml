# Full-fidelity health check of the run-to-failure scenarios: the diagnosis calibration's own
# test (../../diagnosis/scenarios/healthy.yaml: 0.5 Hz +-20 mm sine against a rectangular
# 2 / 7 kN load), 3 s long (9 one-second windows every 0.25 s).
name: rtf-health-check
description: health check, sine position against a rectangular 2 / 7 kN load, 3 s
configuration: test-bed
fidelity: full
duration: 3
seed: 1
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position"]
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: rectangular, low: 2000, high: 7000, period: 4, duty: 0.5}
