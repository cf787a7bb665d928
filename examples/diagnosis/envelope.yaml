# The operating envelope of issue 13, for `emaphm diagnose evaluate --scenario S --envelope
# examples/diagnosis/envelope.yaml` (docs/diagnosis.md §11): each run's duty cycle is drawn from
# these ranges with the run's seed (streams "envelope.shape", "envelope.position", ...), on top
# of the scenario's test bed, logging and faults. The calibration duty cycles
# (calibration/duty-a.yaml, duty-b.yaml) are fixed files, not draws; development draws use seeds
# 1000-..., held-out draws seeds 900000-... (examples/diagnosis/envelope-evaluate.sh).
format: emaphm-duty-cycle-envelope
description: test-bed duty cycles of the landing-gear EMA without recalibration (issue 13)
shapes: {sine: 0.5, chirp: 0.25, trapezoid: 0.25}   # probabilities of the position shapes
position:
  offset: 0.05                 # m, centre of the motion (the ram starts there)
  amplitude: [0.010, 0.035]    # m
  frequency: [0.2, 0.7]        # Hz: sine; chirp start and end (swept over the run); trapezoid cycle
  max_velocity: 0.12           # m/s, the master's velocity limit: amplitude and frequency redrawn
                               # until the command's peak speed is within it
  dwell: [0.1, 0.4]            # trapezoid: fraction of each half cycle spent at rest
load:                          # rectangular
  low: [0, 3000]               # N
  rise: [1500, 8000]           # N, high level above the low one
  period: [2, 8]               # s
  duty: [0.3, 0.7]
ambient_temperature: [253.15, 323.15]   # K
