# The paper's push protocol (Gan et al. 2025, Section 4) on the exact LIPM, with each force
# component narrowed from [-10, 10] N to [-7.775, 7.775] N: falls become rare (2.35e-5 per
# episode in two million), the p ≈ 1e-5 reference against which the rare-event estimates are
# checked (reports/baselines/rare_events.md, docs/estimate.md). The closed-form integrator keeps
# a million-episode reference to minutes.
name: paper-lipm-7.775N
description: the paper's push protocol on the exact LIPM with each force component narrowed to ±7.775 N (a rare-event reference)
plant: lipm
lipm: {integrator: closed_form}   # exact between ticks, 1.8 ms an episode: references of 1e6 episodes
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
    force_N: {x: {uniform: [-7.775, 7.775]}, y: {uniform: [-7.775, 7.775]}, z: {uniform: [-7.775, 7.775]}}
    pulse_s: 0.05
