# gait_forward_gtx3.yaml on plant gtx3_mujoco: the same robot software over MuJoCo's dynamics and
# contact (docs/plants.md §3), every other key unchanged, so that `gaitproof diff` pairs the runs.
# GTX-III gait campaign: walk forward at 0.0625 m/s (0.05 m steps), no disturbances.
name: gait-forward-gtx3-mujoco
description: forward walking on the GTX-III multibody plant, no pushes — on MuJoCo
plant: gtx3_mujoco
robot: ../../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 20
seed: 2025
requirements: ../../spec/requirements/walking_gtx3.yaml
faults: []                           # no pushes: the gait alone
