# Phase-current sensor bias on the envelope (examples/diagnosis/envelope-evaluate.sh): the test
# bed and logging of ../scenarios/healthy.yaml, 60 s, an offset of phase a's current sensor from
# 20 s (one third of the run; the current loop sees the faulted reading). The duty cycle comes
# from --envelope ../envelope.yaml, the offset [A] from --draw faults.0.value=0.5:2.0.
name: envelope-current-sensor-bias
description: phase-a current-sensor bias from 20 s, duty cycle drawn from the envelope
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
  - target: test.sensor.phase_a_current
    kind: bias
    value: 1.0
    profile: {shape: step, start: 20}
