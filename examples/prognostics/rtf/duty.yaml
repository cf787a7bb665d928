# Landing-gear retract/extend cycling on the virtual test bed, in reduced fidelity: the duty
# segment of the run-to-failure scenarios (../rtf-*.yaml). Each 10 s cycle retracts the ram
# 60 mm in 2 s, holds, extends it back in 2 s and holds, against a compressive aerodynamic load
# (the missions set its level and the bay temperature). Two cycles are simulated: the first
# (from rest, with the load ramp) is the settle time of the RTF files (duty.settle_time: 10),
# the second is the cycle repeated over the segment. Mean |F v| = F x 0.12 m / 10 s.
name: rtf-duty
description: retract/extend cycles (2 x 10 s), reduced fidelity, for run-to-failure segments
configuration: test-bed
fidelity: reduced
duration: 20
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
                                   [10.5, 0.02], [12.5, 0.08], [15, 0.08], [17, 0.02],
                                   [20, 0.02]]}
  load: {type: ramp, initial: 0, final: 5000, start: 0, end: 0.5}
