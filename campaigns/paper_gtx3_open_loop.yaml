# The paper's push protocol (Gan et al. 2025, Section 4) on the GTX-III as built (plants/gtx3):
# the open-loop twin of paper_gtx3.yaml (same seed, pushes and gait). push.com is applied on the torso COM.
name: paper-gtx3-open-loop
description: the paper's push protocol on the GTX-III multibody plant (Simbody), open-loop baseline (controller kind open_loop)
plant: gtx3
robot: ../spec/robots/gtx3.yaml
controller: {kind: open_loop, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 200
seed: 2025
requirements: ../spec/requirements/walking_gtx3.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 4.8}
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}
    pulse_s: 0.05
