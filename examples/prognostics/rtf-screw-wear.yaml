# Simulated run-to-failure of the ball screw (docs/prognostics.md §10), with the prognoser of
# screw-wear.yaml:
#   emaphm prognose evaluate screw-wear.yaml --scenario rtf-screw-wear.yaml --runs 100 \
#     --threads 2 --json rtf-screw.json
# The endurance cycling of rtf-bearing-wear.yaml (the same duty and missions); the backlash grows
# by Archard wear of the ball tracks with |F v| (screw-wear.yaml: k = 8e-6, sigma_ln k = 0.5, so
# the median unit fails in about a day). The diagnosis has no backlash estimate: every 3600 s a
# 3 s full-fidelity check under a reversing load (rtf/health-check-screw.yaml) gives the
# lost-motion indicator (prognostics/lost_motion.h), the backlash from the motor angle, the ram
# position and the load cell, with its sigma; that is the prognoser's measurement.
description: ball-screw wear to 100 um of backlash under landing-gear retract/extend cycling
duty:
  scenario: rtf/duty.yaml
  segment_time: 1200              # s of cycling each simulated 10 s cycle stands for
  settle_time: 10                 # s: the first simulated cycle starts from rest (left out)
missions:                         # the operating profile: each segment draws one
  - {name: heavy,  fraction: 0.3, set: ["profiles.load.final=7000"]}
  - {name: normal, fraction: 0.5, set: ["profiles.load.final=5000"]}
  - {name: light,  fraction: 0.2, set: ["profiles.load.final=2000"]}
health_check:
  scenario: rtf/health-check-screw.yaml   # reversing load: the lost-motion indicator
  diagnosis: ../diagnosis/landing-gear.yaml   # loaded but not used: the indicator measures
  interval: 3600                  # s of cycling between health checks
end_of_life:                      # FMECA: the first of these ends the unit's life
  severity: 100.0e-6              # m of total backlash (the config's threshold)
  current_limit_fraction: 0.05    # functional: > 5 % of the check at the drive current limit
  tracking_tolerance: 0.002       # functional: position error above 2 mm on the check
  required_lead: 14400            # s: a warning is timely 4 h (4 checks) before the end of life
max_service_time: 600000
expected_usage: missions          # the prognoser's future use: the missions on a healthy unit
measured_usage: true              # and the stress of each check interval (usage monitoring)
design_algorithm: prog.backlash_trend
seed: 1
