# The same sweep as sweep_zmp_y_lipm.yaml with the open-loop Section 2 planner (fixed footholds
# and step times, ankle-strategy ZMP; paper_lipm_open_loop.yaml): how much of the closed loop's
# survival at each lateral ZMP limit ±λZ_y is the controller's and how much the limit's.
# docs/sweeps.md §4.1 gives the figures.
name: sweep-zmp-y-lipm-open-loop
description: the paper's push protocol on the exact LIPM, open-loop planner, against the lateral ZMP limit ±λZ_y
plant: lipm
lipm: {integrator: closed_form}   # the reference integrator of the rare-event baselines; its verdicts equal CVODE's
robot: ../spec/robots/gtx3.yaml
controller: {kind: open_loop, period_s: 0.008}
gait:
  - {until_s: 20.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 20.0
episodes: 1000
seed: 2025
requirements: ../spec/requirements/walking.yaml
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
    values: [0.010, 0.0125, 0.015, 0.016, 0.017, 0.018, 0.019, 0.020, 0.025, 0.030, 0.035]
