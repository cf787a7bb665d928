# Simulated run-to-failure of phase a's insulation (docs/prognostics.md §10), with the
# prognoser of winding-insulation.yaml:
#   emaphm prognose evaluate winding-insulation.yaml --scenario rtf-winding-insulation.yaml \
#     --runs 100 --threads 2 --json rtf-insulation.json
# The same retract/extend endurance cycling as rtf-bearing-wear.yaml; the winding temperature
# comes from the bed's thermal network carried over the cycling (copper loss of the simulated
# cycle, repeated), so hot-bay missions age the insulation fastest. The health check's
# winding-short estimate is the measurement; the short initiates when the Arrhenius life is
# consumed and grows to 30 % of the turns.
description: winding insulation ageing and inter-turn short growth under retract/extend cycling
duty:
  scenario: rtf/duty.yaml
  segment_time: 1200
  settle_time: 10
missions:
  - {name: hot_bay_heavy, fraction: 0.3,
     set: ["profiles.load.final=7000", "bed.ambient_temperature=323.15"]}
  - {name: normal,        fraction: 0.5, set: ["profiles.load.final=5000"]}
  - {name: cold_light,    fraction: 0.2,
     set: ["profiles.load.final=2000", "bed.ambient_temperature=288.15"]}
health_check:
  scenario: rtf/health-check.yaml
  diagnosis: ../diagnosis/landing-gear.yaml
  interval: 3600
end_of_life:
  severity: 0.3                   # shorted fraction of phase a's turns
  current_limit_fraction: 0.05
  tracking_tolerance: 0.002
  required_lead: 7200             # s
max_service_time: 600000
expected_usage: missions
measured_usage: true
design_algorithm: prog.insulation_trend  # in examples/models/ema-generic-phm.yaml
seed: 1
