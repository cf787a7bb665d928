# Component-level open-loop test of the motor alone: six-step commutation from the rotor angle
# at a fixed duty of the 270 V bus, against a prescribed load torque (data-sheet check).
name: motor-alone
description: Motor alone, six-step at 50 % duty, 0.5 N*m load from 1 s
configuration: motor-alone
duration: 2
seed: 11
logging: {rate: 2000}
motor_test: {mode: duty, duty: 0.5, locked_rotor: false}
profiles:
  load: {type: step, initial: 0, final: 0.5, time: 1}
