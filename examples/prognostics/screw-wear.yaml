# Ball-screw wear: backlash grows with the load carried and the travel (Archard on the ball
# tracks), accelerated to fail in about a day of the landing-gear duty (docs/prognostics.md).
# The diagnosis has no backlash estimator: recorded data must carry a backlash estimate and its
# sigma (`data` below); the simulated run-to-failure (rtf-screw-wear.yaml) measures it with the
# lost-motion indicator on a reversing-load check (prognostics/lost_motion.h).
description: Ball-screw wear to 100 um of backlash on the landing-gear EMA
mechanism: screw_wear
law:                             # degradation/wear.h; omitted keys keep ScrewWearDefaults()
  # Accelerated x800 from 1e-8: life = x_c ln 3 H / (c rho k P) = 86400 s at P = 58.8 W
  # (x_c = 50 um, c = 1.876e4 m/m^3, rho = 0.5, H = 7 GPa).
  wear_coefficient: 8.0e-6
  feedback_severity: 50.0e-6     # m: impact loads across the play double the effective load
  coefficient_scatter: 0.5
end_of_life_severity: 100.0e-6   # m of backlash
usage:                           # expected use: flights (5 min each in this accelerated life)
  mission_duration: 300          # s: one flight; each draws a flight type from the mix
  segments:
    - {name: short_haul, fraction: 0.5, winding_temperature: 345, ram_force: 3500, ram_speed: 0.020}
    - {name: long_haul,  fraction: 0.3, winding_temperature: 335, ram_force: 3000, ram_speed: 0.012}
    - {name: training,   fraction: 0.1, winding_temperature: 360, ram_force: 4000, ram_speed: 0.030}
    - {name: ground_test, fraction: 0.1, winding_temperature: 320, ram_force: 1000, ram_speed: 0.010}
prediction: {interval: 900}
data:
  severity: est.screw.backlash   # a backlash estimate [m] from recorded or simulated data
  sigma: est.screw.backlash.sigma
evaluation:
  measurement_interval: 60
  measurement_sigma: 5.0e-6      # m (assumed lost-motion estimate resolution)
