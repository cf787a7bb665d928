# Winding insulation: Arrhenius ageing of class-F insulation consumes life with the winding
# temperature; at the end of its life an inter-turn short forms and the shorted fraction of
# phase a grows (diagnosis's winding_short severity). Accelerated so that the short forms
# after about 17 h of the landing-gear duty and grows to 30 % in about 7 h more.
description: Inter-turn short initiation and growth from thermal ageing, phase a
mechanism: insulation
law:                             # degradation/insulation.h; omitted keys keep the defaults
  # The mix's mean acceleration factor relative to 155 degC is 7.18e-4; L_ref = 43 s puts the
  # median initiation at 43 / 7.18e-4 = 59900 s, and r_ref = 0.145 /s the growth from
  # s_0 = 0.02 to 0.3 at ln 15 / (0.145 x 7.18e-4) = 26000 s (service: 7.2e7 s, 2.8e-4 /s).
  reference_life: 43.0
  reference_temperature: 428.15  # K, thermal class 155 (F)
  halving_interval: 10.0         # K
  initiation_life: 1.0
  initial_short_fraction: 0.02   # one turn of 50
  growth_rate: 0.145
  life_scatter: 0.3
  growth_scatter: 0.5
end_of_life_severity: 0.3        # 30 % of phase a's turns shorted
usage:                           # expected use: flights (5 min each in this accelerated life)
  mission_duration: 300          # s: one flight; each draws a flight type from the mix
  segments:
    - {name: short_haul, fraction: 0.5, winding_temperature: 345, ram_force: 3500, ram_speed: 0.020}
    - {name: long_haul,  fraction: 0.3, winding_temperature: 335, ram_force: 3000, ram_speed: 0.012}
    - {name: training,   fraction: 0.1, winding_temperature: 360, ram_force: 4000, ram_speed: 0.030}
    - {name: ground_test, fraction: 0.1, winding_temperature: 320, ram_force: 1000, ram_speed: 0.010}
filter: {particles: 3000}       # the growth phase after initiation needs more than 1000 (docs/prognostics.md §7)
prediction:
  interval: 900
  start_severity: 0.04           # predict once the short is seen (0 = from the start)
data:
  severity: diag.severity.winding_short
  sigma: diag.severity.winding_short.sigma
evaluation:
  measurement_interval: 60
  measurement_sigma: 0.01        # about the diagnosis's winding severity RMSE
