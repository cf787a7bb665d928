# Jam on the envelope (examples/diagnosis/envelope-evaluate.sh): the test bed and logging of
# ../scenarios/healthy.yaml, 60 s, a ball-return seizure from 20 s (one third of the run): an
# extra Coulomb force at the nut. The duty cycle comes from --envelope ../envelope.yaml, the force
# [N] from --draw faults.0.force=2000:8000 (a partial jam; the full 20 kN preset stalls the ram).
name: envelope-jam
description: partial jam (extra Coulomb force at the nut) from 20 s, duty cycle drawn from the envelope
configuration: test-bed
fidelity: full
duration: 60
seed: 1
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position"]
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: rectangular, low: 2000, high: 7000, period: 4, duty: 0.5}
faults:
  - preset: jam
    force: 5000
    profile: {shape: step, start: 20}
