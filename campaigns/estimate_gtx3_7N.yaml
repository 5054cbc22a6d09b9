# A rare-event estimate on the multibody robot: the paper protocol on the GTX-III with the force
# components narrowed to [-7, 7] N, judged by the GTX-III requirement set (walking_gtx3.yaml),
# whose CP-02 has a continuous robustness (the capture point's margin, with its 0.4 s tolerance)
# where FALL-01's is a plateau until the robot is lost. docs/estimate.md §5.1.
#   gaitproof estimate campaigns/estimate_gtx3_7N.yaml --requirement CP-02 --method subset \
#     --per-level 500 --budget 3000 --seed 1 --out DIR
name: estimate-gtx3-7N
description: paper protocol on the GTX-III, force components uniform in [-7, 7] N, GTX-III requirement set
plant: gtx3
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 1000
seed: 2025
requirements: ../spec/requirements/walking_gtx3.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 4.8}
    force_N: {x: {uniform: [-7, 7]}, y: {uniform: [-7, 7]}, z: {uniform: [-7, 7]}}
    pulse_s: 0.05
