# Full-fidelity health check of the screw-wear run-to-failure scenario (../rtf-screw-wear.yaml):
# the same 0.5 Hz +-20 mm sine as health-check.yaml, against a load that reverses, a 1 Hz +-3 kN
# sine (five reversals in 3 s). While the load holds the nut on one flank the play is taken up on
# that side; each reversal shifts the drivetrain deflection r theta_m - x by the backlash, which
# the lost-motion indicator (prognostics/lost_motion.h) reads from the motor angle, the ram
# position and the load cell. The load varies along each flank, so the axial compliance (the
# slope of the deflection in F) and the play (the jump at the reversal) are separable; a
# rectangular load would make the two collinear.
name: rtf-health-check-screw
description: health check, sine position against a reversing 1 Hz +-3 kN sine load, 3 s
configuration: test-bed
fidelity: full
duration: 3
seed: 1
solver: {method: rk4, step: 1.0e-4}
logging:
  rate: 1000
  channels: ["cmd.*", "test.sensor.*", "bed.sensor.*", "test.drive.*", "test.motor.speed",
             "test.motor.torque", "test.ram.position"]
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: sine, amplitude: 3000, frequency: 1.0}
