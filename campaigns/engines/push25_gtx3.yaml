# The paper's push protocol on plant gtx3 with each force component in ±25 N (±10 N in
# paper_gtx3.yaml): a push range in which the GTX-III falls in a fair share of the episodes,
# for comparing engines (push25_gtx3.yaml and push25_gtx3_mujoco.yaml differ in the plant only).
name: push25-gtx3
description: the paper's push protocol with ±25 N components on plant gtx3
plant: gtx3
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
    force_N: {x: {uniform: [-25, 25]}, y: {uniform: [-25, 25]}, z: {uniform: [-25, 25]}}
    pulse_s: 0.05
