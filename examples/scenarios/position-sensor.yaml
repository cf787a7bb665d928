# Position sensor fault (reference study): a 1 mm LVDT bias from 5 s to 15 s, then drift at
# 0.2 mm/s from 20 s. The position loop closes on the LVDT, so the ram follows the faulty reading.
name: position-sensor
description: LVDT bias, then drift
configuration: test-bed
duration: 30
seed: 6
logging: {rate: 1000}
parameters: {test.ram.initial_position: 0.03, load.ram.initial_position: 0.07}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: constant, value: 2000}
faults:
  - preset: position-sensor
    mode: bias
    value: 1.0e-3
    profile: {shape: step, start: 5, end: 15}
  - preset: position-sensor
    mode: drift
    value: 2.0e-4
    profile: {shape: step, start: 20, end: 30}
