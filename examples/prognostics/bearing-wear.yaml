# Bearing wear tracked from the diagnosis's bearing_wear severity (extra friction as a fraction
# of the motor's torque capacity), with an accelerated wear coefficient so that a unit runs to
# failure in about a day of the landing-gear duty below (docs/prognostics.md).
#   emaphm prognose run examples/prognostics/bearing-wear.yaml diag.h5 --summary-json prog.json
#   emaphm prognose evaluate examples/prognostics/bearing-wear.yaml --synthetic --runs 200 --json eval.json
description: Support-bearing wear (Archard with wear feedback) on the landing-gear EMA
mechanism: bearing_wear          # insulation | bearing_wear | screw_wear
law:                             # degradation/wear.h; omitted keys keep BearingWearDefaults()
  # Accelerated x250 from the service value 1e-8: life = x_c ln 3 H / (c rho k P) = 86400 s at
  # the mix's mean power P = 58.8 W (x_c = 0.05, c = 1e8 /m^3, rho = 0.3, H = 7 GPa).
  wear_coefficient: 2.5e-6
  hardness: 7.0e9                # Pa, AISI 52100 at ~60 HRC
  sliding_ratio: 0.3             # 2 % micro-slip at a 12 mm pitch radius, 5 mm lead
  severity_per_volume: 1.0e8     # friction fraction per m^3 of worn raceway
  feedback_severity: 0.05        # the effective load doubles at 5 % extra friction
  coefficient_scatter: 0.5       # lognormal sigma of k between units
  rate_volatility: 0.0
end_of_life_severity: 0.1        # extra friction of 10 % of the torque capacity
usage:                           # expected use: flights (5 min each in this accelerated life)
  mission_duration: 300          # s: one flight; each draws a flight type from the mix
  segments:
    - {name: short_haul, fraction: 0.5, winding_temperature: 345, ram_force: 3500, ram_speed: 0.020}
    - {name: long_haul,  fraction: 0.3, winding_temperature: 335, ram_force: 3000, ram_speed: 0.012}
    - {name: training,   fraction: 0.1, winding_temperature: 360, ram_force: 4000, ram_speed: 0.030}
    - {name: ground_test, fraction: 0.1, winding_temperature: 320, ram_force: 1000, ram_speed: 0.010}
initial: {time: 0, severity: 0}  # a new bearing at t = 0
filter: {particles: 1000, resample_threshold: 0.5, parameter_discount: 0.98, seed: 1}
prediction:
  samples: 1000
  interval: 900                  # s between predictions
  interval_probability: 0.9      # rul_lower_s / rul_upper_s: the central 90 % interval
data:                            # channels of a diagnosis output (emaphm diagnose run -o)
  severity: diag.severity.bearing_wear
  sigma: diag.severity.bearing_wear.sigma
metrics: {alpha: 0.2, beta: 0.5, horizon_alpha: 0.1, cra_weighting: linear}
evaluation:                      # synthetic-law trajectories (prognose evaluate --synthetic)
  measurement_interval: 60       # s between severity estimates
  measurement_sigma: 0.002       # about the diagnosis's bearing severity RMSE (docs/diagnosis.md)
  max_duration: 1.0e6
