# paper_gtx3.yaml on plant gtx3_mujoco: the same robot software over MuJoCo's dynamics and
# contact (docs/plants.md §3), every other key unchanged, so that `gaitproof diff` pairs the runs.
# The paper's push protocol (Gan et al. 2025, Section 4) on the GTX-III as built (plants/gtx3):
# identical to paper_lipm.yaml except for the plant. push.com is applied on the torso COM.
name: paper-gtx3-mujoco
description: the paper's push protocol on the GTX-III multibody plant, closed-loop capture-step controller — on MuJoCo
plant: gtx3_mujoco
robot: ../../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 1000
seed: 2025
requirements: ../../spec/requirements/walking_gtx3.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 4.8}
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}
    pulse_s: 0.05
