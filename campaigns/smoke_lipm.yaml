# A seconds-long campaign for the test suite: the paper's protocol, shortened.
name: smoke-lipm
description: short paper-protocol campaign on the LIPM (used by the tests)
plant: lipm
lipm: {integrator: cvode}         # not the default ARKODE: its exports and the smoke baseline are test fixtures made with CVODE
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 8.0, vx_mps: 0.0625}
duration_s: 8.0
episodes: 24
seed: 7
requirements: ../spec/requirements/walking.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 1.6}
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}
    pulse_s: 0.05
