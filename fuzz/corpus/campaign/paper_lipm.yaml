# The paper's push protocol (Gan et al. 2025, Section 4) on the exact LIPM.
# Walk straight at the velocity that gives 0.05 m steps with a 0.8 s support switch; from
# t = 4.8 s (three gait cycles), at the start of each gait cycle of two steps, one impulse
# through the COM with each of its x, y, z components uniform in [-10, 10] N.
name: paper-lipm
description: the paper's push protocol on the exact LIPM, closed-loop capture-step controller
plant: lipm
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
