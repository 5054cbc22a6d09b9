# The choice of the shipped lateral ZMP limit ±λZ_y (docs/sweeps.md §4.1): the paper's push
# protocol on the GTX-III multibody plant at the two candidate limits, ±0.015 m and ±0.020 m,
# 1000 pushed episodes each, the same episodes at both (common random numbers). Point 0 is the
# committed paper_gtx3.json baseline; `--seed 2026` gives a second, independent set of scenarios.
name: zmp-y-choice-gtx3
description: the paper's push protocol on the GTX-III at the lateral ZMP limits ±0.015 m and ±0.020 m, paired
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
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}
    pulse_s: 0.05
sweep:
  - name: zmp_y_limit_m
    paths:                       # the symmetric limit ±v: hi = v, lo = -v
      - robot.limits.zmp_y_m[1]
      - -robot.limits.zmp_y_m[0]
    values: [0.015, 0.020]
