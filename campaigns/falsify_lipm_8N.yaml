# The paper's push protocol on the LIPM with each force component narrowed to ±8 N, where about
# one episode in 140 falls (a rare-enough event to compare falsification against random search;
# scripts/falsify_benchmark.sh).
name: falsify-lipm-8N
description: paper protocol on the LIPM, force components uniform in [-8, 8] N
plant: lipm
lipm: {integrator: cvode}         # not the default ARKODE: the falsification figures in docs/measurements.md were measured with CVODE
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
    force_N: {x: {uniform: [-8, 8]}, y: {uniform: [-8, 8]}, z: {uniform: [-8, 8]}}
    pulse_s: 0.05
