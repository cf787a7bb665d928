# Fault-insertion campaign over the bundled generic EMA design model (docs/campaigns.md):
# every failure mode with a `simulator:` link is inserted at `levels` severities spread over its
# severity_range, at each point of the operating envelope, on dispersed units; healthy runs
# measure the false-alarm rate. Run it with
#   emaphm campaign run examples/campaigns/ema-generic.yaml -o results.sqlite
#   emaphm campaign summary results.sqlite --json summary.json
#   emaphm design analyze examples/models/ema-generic.yaml --measured summary.json
# The default size is small (the README's main job); raise levels, replicates, draws and
# healthy.runs for figures with narrow intervals.
name: ema-generic
model: ../models/ema-generic.yaml
diagnosis: ../diagnosis/landing-gear.yaml      # config with its calibration
scenario: ../diagnosis/scenarios/healthy.yaml  # the test bed, logging and base duty cycle
failure_modes: all          # or a list of failure-mode ids (each needs a simulator link)
levels: 2                   # severities per mode, spread over its severity_range
severities:                 # explicit levels for some modes (units of the simulator target)
  motor.winding_short: [0.9, 0.75]           # turns fraction (10 % and 25 % of phase a shorted)
onset: {time: 6.0, ramp: 0.0}   # s; ramp > 0: linear from time to time + ramp
duration: 16                # s simulated per run
fidelity: full
seed: 12
time_limit: 120             # s wall clock per run (status "timeout" beyond)
replicates: 1               # dispersed units per (mode, level, envelope point)
envelope:
  duty_cycles:              # named duty cycles: overrides of the base scenario
    nominal: {}
  draws: 2                  # envelope points drawn per duty cycle from the ranges
  ranges:                   # uniform in [lo, hi]; any scenario key or parameter
    profiles.position.amplitude: [0.015, 0.025]   # m
    profiles.load.high: [5000, 7000]              # N
    bed.ambient_temperature: [273.15, 313.15]     # K
dispersion:                 # unit-to-unit relative sigma of test-bed parameters
  test.motor.resistance: 0.03
  test.bearing.coulomb: 0.1
  test.screw.efficiency_forward: 0.005
healthy: {runs: 3}          # healthy runs per envelope point (false-alarm rate)
diagnosis_outputs:          # diagnosis output -> FMECA failure modes and algorithm
  winding_short:
    failure_modes: [motor.winding_short]
    algorithm: diag.winding_estimator
    severity: {scale: -1, offset: 1}          # diagnosed 1 - n from the inserted turns fraction n
  bearing_wear:
    failure_modes: [motor.bearing_wear]
    algorithm: prog.friction_trend
  position_sensor:
    failure_modes: [lvdt.bias]
    algorithm: diag.position_crosscheck
  demagnetization:          # a winding alarm whose phases stay symmetric (docs/diagnosis.md §4)
    failure_modes: [motor.demagnetization]
    severity: {scale: -1, offset: 1}          # flux fraction inserted, the flux lost diagnosed
  backlash:                 # the play indicator; or the group {position_sensor, backlash}
    failure_modes: [ballscrew.track_wear]
    algorithm: prog.backlash_trend
  jam:                      # a friction beyond what bearing wear reaches
    failure_modes: [ballscrew.jam]
    # jam force F [N] inserted, its torque r F / (k_t I_max) diagnosed as a fraction of capacity:
    # r = 5 mm / (2 pi 3) = 2.6526e-4 m/rad, k_t I_max = 0.5 * 7 = 3.5 N m. Beyond the drive's
    # torque (F > 13.2 kN) the diagnosis gives a lower bound (the stall excess), not an estimate.
    severity: {scale: 7.5788e-5, offset: 0}
  unknown: {}               # detects, isolates nothing
