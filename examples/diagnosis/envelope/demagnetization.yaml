# Demagnetisation on the envelope (examples/diagnosis/envelope-evaluate.sh): the test bed and
# logging of ../scenarios/healthy.yaml, 60 s, magnet flux loss from 20 s (one third of the run).
# The duty cycle comes from --envelope ../envelope.yaml, the severity (fraction of the flux
# lost: k_t and the back-EMF of all three phases fall alike) from --draw faults.0.severity=0.05:0.2.
name: envelope-demagnetization
description: magnet flux loss from 20 s, duty cycle drawn from the envelope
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
  - preset: demagnetization
    severity: 0.1
    profile: {shape: step, start: 20}
