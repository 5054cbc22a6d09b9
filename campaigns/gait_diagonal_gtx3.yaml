# GTX-III gait campaign: diagonal walking, no disturbances.
name: gait-diagonal-gtx3
description: diagonal walking on the GTX-III multibody plant, no pushes
plant: gtx3
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.05, vy_mps: 0.02, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 20
seed: 2025
requirements: ../spec/requirements/walking_gtx3.yaml
faults: []                           # no pushes: the gait alone
