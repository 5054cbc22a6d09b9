# Which of the paper protocol's assumptions (paper_lipm.yaml) carry its outcome on the exact
# LIPM: Sobol' indices (gaitproof sensitivity, docs/sensitivity.md) of CP-01's failure and worst
# margin with respect to five parameters, each read as a uniform range [min, max] of its values,
# and the episode's own draws (the pushes). The ranges: the controller's lateral ZMP limit ±λZ_y
# about the design's ±0.015 m (spec/robots/gtx3.yaml; the sole allows ±0.04 m), the push's pulse
# length (a factor on the protocol's 0.05 s), the force range (a factor on each component's
# [-10, 10] N), the robot mass about the paper's 4.8 kg (the LIPM's dynamics are mass-free but for
# a push's acceleration F/m, and the controller does not use it), and the control period about
# its 0.008 s. docs/sensitivity.md §5 gives the measured indices and the command.
name: sensitivity-lipm
description: Sobol' indices of the paper's push protocol on the exact LIPM over five assumptions and the pushes
plant: lipm
lipm: {integrator: closed_form}   # the reference integrator of the rare-event baselines; its verdicts equal CVODE's
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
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
    values: [0.015, 0.025]
  - name: pulse_scale
    path: faults[0].pulse_s
    scale: true
    values: [0.5, 2.0]
  - name: force_scale
    paths:
      - faults[0].force_N.x
      - faults[0].force_N.y
      - faults[0].force_N.z
    scale: true
    values: [0.8, 1.2]
  - name: mass_kg
    path: robot.mass_kg
    values: [4.3, 5.3]
  - name: control_period_s
    path: controller.period_s
    values: [0.006, 0.010]
