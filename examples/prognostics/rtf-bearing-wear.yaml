# Simulated run-to-failure of the support bearing (docs/prognostics.md §10), with the prognoser
# of bearing-wear.yaml:
#   emaphm prognose evaluate bearing-wear.yaml --scenario rtf-bearing-wear.yaml --runs 100 \
#     --threads 2 --json rtf-bearing.json
# An accelerated endurance test on the virtual test bed: retract/extend cycles (rtf/duty.yaml,
# reduced fidelity) at three aerodynamic loads, each simulated cycle standing for 1200 s of
# cycling; every 3600 s a 3 s full-fidelity health check (rtf/health-check.yaml) is diagnosed
# with the bundled calibration, and its bearing-friction estimate is the prognoser's
# measurement. The unit's wear coefficient is drawn from the law's scatter (bearing-wear.yaml:
# k = 2.5e-6, sigma_ln k = 0.5), so the median unit fails in about a day.
description: bearing wear to 10 % extra friction under landing-gear retract/extend cycling
duty:
  scenario: rtf/duty.yaml
  segment_time: 1200              # s of cycling each simulated 10 s cycle stands for
  settle_time: 10                 # s: the first simulated cycle starts from rest (left out)
missions:                         # the operating profile: each segment draws one
  - {name: heavy,  fraction: 0.3, set: ["profiles.load.final=7000"]}
  - {name: normal, fraction: 0.5, set: ["profiles.load.final=5000"]}
  - {name: light,  fraction: 0.2, set: ["profiles.load.final=2000"]}
health_check:
  scenario: rtf/health-check.yaml
  diagnosis: ../diagnosis/landing-gear.yaml   # with its calibration
  interval: 3600                  # s of cycling between health checks
end_of_life:                      # FMECA: the first of these ends the unit's life
  severity: 0.1                   # extra friction, fraction of the torque capacity
  current_limit_fraction: 0.05    # functional: > 5 % of the check at the drive current limit
  tracking_tolerance: 0.002       # functional: position error above 2 mm on the check
  required_lead: 14400            # s: a warning is timely 4 h (4 checks) before the end of life
max_service_time: 600000
expected_usage: missions          # the prognoser's future use: the missions on a healthy unit
measured_usage: true              # and the stress of each check interval (usage monitoring)
design_algorithm: prog.friction_trend  # in examples/models/ema-generic-phm.yaml
seed: 1
