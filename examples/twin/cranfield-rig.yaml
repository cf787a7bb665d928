# Digital twin of the Cranfield linear-actuator rig (../shared/data/cranfield-linear-actuator/README.md).
# Every value is either from the README (R), the NEMA 34 class of the 4.6 N*m motor (C), a
# physical estimate from the geometry (G), or identified from healthy runs 1-4 (T: written by
# `emaphm twin tune`, docs/twin.md). Units SI.
motor:                       # hybrid stepper, NEMA 34, 114 mm body class
  rotor_teeth: 50            # C: 1.8 deg full step
  rated_current: 5.0         # C: A per phase (typical 4.6 N*m NEMA 34 datasheets: 4.2-6.0 A)
  torque_constant: 0.65      # C: sqrt(2) k I_rated = 4.6 N*m holding torque (R)
  resistance: 0.6            # C: ohm per phase (0.4-0.9 in the class)
  inductance: 5.5e-3         # C: H per phase (3-7 mH in the class)
  detent_torque: 0.1         # C: about 2 % of the holding torque
  rotor_inertia: 1.4e-4      # C: kg*m^2 (1.3-1.5 kg*cm^2 for the 114 mm body)
drive:                       # current-regulated microstepping drive
  bus_voltage: 48.0          # C: typical DC bus for NEMA 34 drives
  current_bandwidth: 1.0e4   # C: rad/s current loop
  run_current: 4.0           # C: A amplitude set on the drive (below rated)
  quiescent_power: 7.3       # T
  efficiency: 0.83           # T
  supply_current_limit: 1.13 # T: the flat drive current at -40 kgf extension
screw:
  lead: 5.0e-3               # R
  pitch_diameter: 0.016      # G: 16 mm screw class for a 5 mm lead, 3.15 mm balls
  ball_diameter: 3.15e-3     # R
  balls: 60                  # G: ~3 loaded turns of 16 balls each
  nut_length: 0.04           # G
  inertia: 3.0e-5            # G: 16 mm x 0.3 m steel screw (2.5e-5) + coupling
  stiffness: 4.4e6           # G, T: N/m screw, nut, load cell and frame in series
  backlash: 0.0              # R: anti-backlash (preloaded) nut
load_train:                  # twin/nut.h; the README is silent
  nut_mass: 2.0              # G: double nut ~0.4 kg, carriage ~1 kg, load cell half and rod end
  restitution: 0.5           # G: steel ball on steel groove through a grease film
  cell_stiffness: 0.0        # ideal load force (the load actuator's loop is not identified)
  bandwidth: 125.0           # G: ~20 Hz force loop of a stepper-driven load actuator
friction:                    # T (identified); motor, bearing and ball-contact losses on the screw side

  coulomb_extend: 470.0
  coulomb_retract: 440.0
  load_coefficient: 0.5
  seal_drag: 0.0
  stroke_slope: 0.0          # T: friction along the stroke, F_1 P1(xi) + F_2 P2(xi) (straightness,
  stroke_curvature: 0.0      #    alignment with the guides; the README is silent)
  viscous: 500.0
  smoothing_speed: 1.0e-3
  rotor_damping: 0.005       # G: damps the 140 Hz rotor-on-field resonance (bearings, eddy currents)
controller:                  # position loop on the potentiometer, T
  kp: 5.0
  ki: 10.0
  period: 0.04
  max_speed: 0.1
  max_acceleration: 0.3      # C, T: step-generator ramp
profile:                     # R: 120 mm in 5 s, 3 s dwell; files start one sample after motion start
  low: 0.020
  high: 0.140
  move_time: 5.0
  dwell: 3.0
  lead_in: 0.04
  settle: 3.0
sensors:                     # R: 25 Hz; noise levels from the dwell scatter of healthy cycles
  sample_period: 0.04
  samples: 324
  position_noise: 2.5e-4
  current_noise: 0.03
  current_tau: 0.005
electrical: ideal_current
step: 1.0e-4
