# One landing-gear retract/extend cycle on the virtual test bed, in reduced fidelity: the duty
# segment of the run-to-failure scenarios (../rtf-*.yaml). The ram retracts 60 mm in 2 s,
# holds, extends back in 2 s and holds, against a compressive aerodynamic load (the missions
# set its level and the bay temperature). Mean |F v| = F x 0.12 m / 10 s (0.012 m/s).
name: rtf-duty
description: retract/extend cycle (10 s), reduced fidelity, for run-to-failure segments
configuration: test-bed
fidelity: reduced
duration: 10
seed: 1
solver: {method: rk4, step: 5.0e-4}
logging:
  rate: 100                       # the thermal network is binned at 0.5 s
  channels: ["test.energy.copper", "test.motor.winding_temperature", "bed.load_cell.force",
             "test.ram.velocity"]
parameters:
  test.ram.initial_position: 0.02
  load.ram.initial_position: 0.08
  bed.ambient_temperature: 313.15  # 40 degC wheel bay (missions may change it)
profiles:
  position: {type: table, points: [[0, 0.02], [0.5, 0.02], [2.5, 0.08], [5, 0.08], [7, 0.02],
                                   [10, 0.02]]}
  load: {type: ramp, initial: 0, final: 5000, start: 0, end: 0.5}
