# Model-based diagnosis of the landing-gear test EMA (docs/diagnosis.md).
# Works on the output of `emaphm simulate` for the scenarios in examples/scenarios/ and
# examples/diagnosis/scenarios/; for recorded data add a `channel_map:` section.
description: landing-gear EMA, reduced-order model, 1 s windows every 0.25 s
calibration: landing-gear.calibration.json   # written by `emaphm diagnose calibrate`
model:                       # geometry, ratings and starting values of the calibration
  lead: 0.005                # m/rev
  gear_ratio: 3              # motor turns per screw turn
  current_limit: 7.0         # A, DC-equivalent drive current limit (torque capacity = k_t * this)
  temp_coefficient: 0.00393  # 1/K, copper
  temp_ref: 293.15           # K
  friction_smoothing_speed: 0.5  # rad/s
  torque_constant: 0.5       # N*m/A   (start value, calibrated)
  resistance_ref: 1.2        # ohm     (start value, calibrated)
  coulomb: 0.02              # N*m     (start value, calibrated)
  viscous: 3.0e-5            # N*m*s/rad
  inertia: 2.5e-4            # kg*m^2
  efficiency_drive: 0.855
  efficiency_back: 0.76
input:
  skip_nan: false            # true: drop rows with NaN samples (with a warning)
  current_method: angle      # torque current from phase currents and encoder angle (or command_sign)
  back_emf: trapezoidal      # or sinusoidal
  pole_pairs: 4
  angle_offset: 0.0          # rad, electrical angle of phase a at encoder zero
  position_reference: run_start  # x_0 of x = s*theta + x_0 from each run's first second (the
                             # encoder counts from 0 at power-up); or: calibration
  position_reference_time: 1.0 # s
window:
  length: 1.0                # s
  step: 0.25                 # s (75% overlap)
  bin: 0.01                  # s, averaging bin of the reduced model
  extend: 4                  # where no window has identified kappa for (k-1) lengths (slow moves with
                             # long dwells), a k = 2, 4 times longer one ending there, on every k-th
                             # step (docs/diagnosis.md §3 "Extended windows")
  limit_guard: 0.02          # s, samples this close to current limiting are excluded (5 ms left
                             # kappa errors of 0.025 in the bins after saturation: healthy
                             # envelope draws 1015, 900004, docs/diagnosis.md §11)
  residual_limit_guard: 0.04 # s, bins this close to current limiting are fitted but left out of the
                             # residual RMS: the drive's recovery from the limit raised `unknown`
                             # on fast, heavily loaded trapezoids (docs/diagnosis.md §11, seventh round)
  ripple_harmonics: 1        # the 1 kHz log aliases the commutation ripple 6 f_e: bins within
                             # 20 / (pi length) = 6.4 Hz of an alias are excluded from the torque and
                             # power equations, those within half the bin rate (50 Hz) from the
                             # residual RMS (docs/diagnosis.md §11, fourth round); 0 = off
estimator:
  loss: huber
  loss_scale: 2.0
  max_iterations: 30
  min_speed: 5.0             # rad/s
  min_moving_fraction: 0.3
  min_valid_fraction: 0.5
  min_position_range: 0.002  # m
  max_kappa_sigma: 0.05
  min_direction_fraction: 0.15 # both directions of motion needed to separate friction from load
  prior_resistance: 0.2      # relative sigma of the R_ref prior (around the calibrated value)
  prior_viscous: 5.0e-5      # N*m*s/rad, sigma of the viscous-friction prior
  power_weight: 0.1          # weight of the bus-power equation (1 = its healthy residual scale)
  prior_inertia: 0.04        # relative sigma of the per-window inertia estimate around calibration
  prior_efficiency_drive: 0.0  # relative sigma of eta_d around calibration while not tracked (0 = fixed)
  min_sigma_efficiency_drive: 0.002 # relative floor of the tracked eta_d prior's sigma
  covariance_lag: 10         # bins, Bartlett bandwidth of the autocorrelation-consistent covariance
  leverage_correction: true  # each sigma at least the leave-one-out (HC3) sandwich's: a light-load
                             # kappa resting on two or three bins is not taken as known better
                             # than those bins allow (docs/diagnosis.md §3, §11 sixth round)
efficiency_tracking:         # eta_d from the ratio of back-driven to driving load slopes (kappa-free)
  time_constant: 60.0        # s, exponential weighting of the past bins (0 = off: eta_d fixed)
  min_speed: 5.0             # rad/s
  min_load_spread: 0.2       # N*m, weighted sd of the reflected load s*F within a quadrant cell
  min_bins: 200              # effective bins per cell before the tracked value is used
  correlation_bins: 1        # variance inflation 1 + 2 L for correlated bin residuals
  max_relative_sigma: 0.006  # the tracked value is used once its relative sigma is below this
  max_kappa_deviation: 0.015 # hold (learn nothing) while the latest |kappa - 1| exceeds this
  max_friction_deviation: 0.005 # ... or the Coulomb excess exceeds this fraction of capacity
recursive:
  enabled: true
  forgetting_time: 2.0       # s
  filter_time_constant: 0.01 # s
detection:
  false_alarm_rate: 0.1      # per hour (1 per 10 h), all indicators together
  persistence: 2             # windows
  clear_ratio: 0.7
  max_margin: 1.25
  common_onset: 1.0          # s: winding and friction exceeding together from onsets this close
                             # hold until a window wholly after the later onset (a step inside)
  friction_change_ratio: 0.0 # off; 2 defers winding evidence of windows whose friction sigma is 2x the
                             # recent median (a friction step inside): fewer bearing-wear runs with a
                             # winding alarm, later winding detection (docs/diagnosis.md §11 seventh round, part 5)
  sequential: true           # an exceedance adds d / level (> 1) to the evidence, confirmed at
                             # `persistence`: a window at >= 2x its level confirms alone (§4)
  # floors of the thresholds; friction 1.5% of capacity keeps the cross-talk of a severe winding
  # short (>50% of a phase's turns, friction estimate up to ~1.9%) from isolating as bearing wear
  min_threshold: {winding: 0.02, friction: 0.015, bias: 0.0002, gain: 0.005, residual: 3.0}
isolation:                   # winding alarms only: short (and its phase) or demagnetisation
  phase_asymmetry: true      # from the measured phase currents (docs/diagnosis.md §4); never alarms
  group_undecided: false     # true: undecided and below h_a reports {winding_short, demagnetization}
  min_current: 0.5           # A: samples whose local mean |i| is below this are skipped
  max_period: 0.1            # s: longest electrical period used for the local mean of |i|
  covariance_lag: 10         # bins, autocorrelation-consistent sigma
  min_samples: 100           # usable samples per window
  min_threshold: 0.02        # smallest asymmetry that names a short (healthy units 0.002-0.005)
  z: 3.09                    # quantile of the short / demagnetisation decisions (1e-3 each)
  phase_agreement: 0.8       # name the phase only if this fraction of significant windows agree
separation:                  # backlash and jam told from the modes they move (docs/diagnosis.md §4)
  backlash: true             # play from the flank offsets; a one-sided-load offset of lost motion's sign -> {position_sensor, backlash}
  jam: true                  # friction beyond bearing wear -> jam; kappa > 1 episodes -> unknown
  min_force: 500             # N: bins with |F| below it are left out of the play fit
  min_flank_bins: 10         # bins on each flank for the play to be observable
  min_play: 1.0e-4           # m: floor of the play threshold
  jam_friction: 0.12         # of torque capacity: above the bearing wear the diagnosis sizes (2-6 %)
  bearing_wear_max: 0.3      # of torque capacity: the design model's largest bearing wear; a jam episode
                             # whose friction stays at or below it -> {bearing_wear, jam}, beyond -> jam
  kappa_memory: 5.0          # s: winding alarms this soon after a kappa significantly above 1 -> unknown
  stall_fraction: 0.5        # a window this much current-limited with the motor still (< stall_speed),
  stall_speed: 5.0           # rad/s, the load explaining < 1 - jam_friction of the capacity: a stalled jam
  stall_residual_memory: 5.0 # s: a stall this soon after a residual alarm (a commutation fault) -> unknown
severity_tracking:           # the severity given every window so far (docs/diagnosis.md §4 "Tracked severity")
  enabled: true
  # per sqrt(s): the drift the tracker follows smoothly, 1 % of each mode's full scale (a step
  # beyond the gate restarts it at once); modes left out report their window's severity
  rate_sigma: {winding_short: 0.01, bearing_wear: 0.002, position_sensor: 5.0e-5,
               demagnetization: 0.0033, jam: 0.002}
  gate: 3.0                  # innovation gate, standard deviations of the innovation
  reset_after: 1             # gated windows in a row that restart the track at the last one
evaluation:
  full_scale: {winding_short: 1.0, bearing_wear: 0.2, position_sensor: 0.005}
  detect_level: {winding_short: 0.05, bearing_wear: 0.01, position_sensor: 0.0005}
  mild_fraction: 0.3
calibration_solver:          # `diagnose calibrate`'s torque and power fit (Ceres, two passes)
  max_iterations: 100        # per pass; a pass that stops here is reported, nothing is written
  loss_scale: 3.0            # Huber scale in units of the residual scale
