# The landing-gear test bed started at the other end of the stroke: the sine starts at its
# highest point (0.08 m) with zero velocity, against a compressive load stepping between 2 and
# 4 kN. A healthy run: with the start-position reference of the diagnosis (docs/diagnosis.md
# §1) it gives no detection, like landing-gear.yaml that starts at 0.02 m.
name: landing-gear-extended
description: Landing-gear EMA started extended (0.08 m), sine position against a 2-4 kN load
configuration: test-bed
fidelity: full
duration: 20
seed: 7
solver: {method: rk4, step: 1.0e-4}
logging: {rate: 1000}
parameters:
  test.ram.initial_position: 0.08
  load.ram.initial_position: 0.02
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.03, frequency: 0.5, phase: 1.5707963267948966}
  load: {type: rectangular, low: 2000, high: 4000, period: 5, duty: 0.5}
