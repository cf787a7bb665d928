# Tuned by: emaphm twin tune examples/twin/cranfield-rig.yaml --data ../shared/data/cranfield-linear-actuator (runs 1,2,3,4), 25 iterations, cost 1516.64 -> 1291.26
# Tuned parameters (start -> value):
#   controller.kp 5 -> 4.50542
#   controller.ki 10 -> 9.62773
#   friction.coulomb_extend 470 -> 480.561
#   friction.coulomb_retract 440 -> 449.283
#   friction.load_coefficient 0.5 -> 0.467524
#   drive.quiescent_power 7.3 -> 7.43338
#   drive.efficiency 0.83 -> 0.833699
#   drive.supply_current_limit 1.13 -> 1.12937
#   screw.stiffness 4.4e+06 -> 3.60819e+06
#   sensors.current_tau 0.005 -> 0.002
#   controller.max_acceleration 0.3 -> 0.105039
# Round 3 (issue 19): the load train tuned alone from the table above with load_train.cell_stiffness 2e7,
# bandwidth 125 as start: emaphm twin tune examples/twin/cranfield-rig-tuned.yaml --data
# ../shared/data/cranfield-linear-actuator --parameters load_train.cell_stiffness,load_train.bandwidth
# (runs 1,2,3,4), 25 iterations, cost 1247.12 -> 1211.15 (the table without the load train: 1291.26):
#   load_train.cell_stiffness 2e+07 -> 6.77775e+06
#   load_train.bandwidth 125 -> 54.231
motor:
  rotor_teeth: 50
  rated_current: 5
  torque_constant: 0.65
  resistance: 0.6
  inductance: 0.0055
  detent_torque: 0.1
  rotor_inertia: 0.00014
drive:
  bus_voltage: 48
  current_bandwidth: 10000
  run_current: 4
  quiescent_power: 7.433377996536858
  efficiency: 0.833698805604879
  supply_current_limit: 1.1293693611640827
screw:
  lead: 0.005
  pitch_diameter: 0.016
  ball_diameter: 0.00315
  balls: 60
  nut_length: 0.04
  inertia: 3e-05
  stiffness: 3608185.233888928
  backlash: 0
load_train:
  nut_mass: 2
  restitution: 0.5
  cell_stiffness: 6777746.777104128
  bandwidth: 54.231045244536546
friction:
  coulomb_extend: 480.56147493493705
  coulomb_retract: 449.2833186822854
  load_coefficient: 0.4675238510875464
  seal_drag: 0
  stroke_slope: 0
  stroke_curvature: 0
  viscous: 500
  smoothing_speed: 0.001
  rotor_damping: 0.005
controller:
  kp: 4.505415524333173
  ki: 9.627729761598765
  period: 0.04
  max_speed: 0.1
  max_acceleration: 0.10503932816321139
profile:
  low: 0.02
  high: 0.14
  move_time: 5
  dwell: 3
  lead_in: 0.04
  settle: 3
sensors:
  sample_period: 0.04
  samples: 324
  position_noise: 0.00025
  position_tau: 0
  current_noise: 0.03
  current_tau: 0.002
  current_offset: 0
electrical: ideal_current
step: 0.0001
