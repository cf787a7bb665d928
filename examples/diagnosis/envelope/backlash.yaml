# Backlash on the envelope (examples/diagnosis/envelope-evaluate.sh): the test bed and logging of
# ../scenarios/healthy.yaml, 60 s, free play in the drivetrain from 20 s (one third of the run).
# The duty cycle comes from --envelope ../envelope.yaml, the total free play at the ram [m] from
# --draw faults.0.value=0.0002:0.001.
name: envelope-backlash
description: drivetrain backlash from 20 s, duty cycle drawn from the envelope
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
  - preset: backlash
    value: 5.0e-4
    profile: {shape: step, start: 20}
