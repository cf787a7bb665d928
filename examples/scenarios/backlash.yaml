# Backlash: 0.5 mm of free play in the drivetrain appearing at 5 s, under a load that reverses
# sign (rectangular +-2 kN), so the ram crosses the dead zone at every reversal.
name: backlash
description: Drivetrain backlash of 0.5 mm from 5 s
configuration: test-bed
duration: 15
seed: 8
logging: {rate: 1000}
parameters: {test.ram.initial_position: 0.02, load.ram.initial_position: 0.08}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: -1.5707963267948966}
  load: {type: rectangular, low: -2000, high: 2000, period: 2, start: 1}
faults:
  - preset: backlash
    value: 5.0e-4
    profile: {shape: step, start: 5}
