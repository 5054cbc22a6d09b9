# Survival of the paper's push protocol (paper_gtx3.yaml) against the controller's lateral ZMP
# limit: the bounds on λ·Z_y, ±0.015 m in spec/robots/gtx3.yaml, an assumption of the design
# (the paper does not give it). The sole is 0.08 m wide (±0.04 m about the ankle). Every point runs
# the same 100 pushed episodes (common random numbers), so points compare paired.
# docs/sweeps.md §4.1 says what it measures for the shipped default; its figure is yet to be
# measured on the current robot (docs/measurements.md §10 gives the command).
name: sweep-zmp-y-gtx3
description: the paper's push protocol on the GTX-III multibody plant against the lateral ZMP limit ±λZ_y
plant: gtx3
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 100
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
    values: [0.010, 0.015, 0.020, 0.025, 0.030, 0.035]
