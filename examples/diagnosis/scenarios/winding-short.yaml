# Winding short in phase a: mild (10% of the turns shorted) from 4 s, deteriorating from 12 s to
# 80% at 24 s - where the drive reaches its current limit under the 7 kN load - then slowly
# recovering to healthy by 36 s. Sine position, rectangular load as in healthy.yaml.
name: diagnosis-winding-short
description: phase-a winding short, mild then deteriorating and recovering
configuration: test-bed
fidelity: full
duration: 40
seed: 11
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
    severity: 0.8
    profile:
      shape: piecewise       # level x severity: 0.1 from 4 s, 0.8 at 24-28 s, 0 at 36 s
      points: [[0, 0], [4, 0], [4, 0.125], [12, 0.125], [24, 1], [28, 1], [36, 0]]
