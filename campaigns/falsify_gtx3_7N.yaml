# The paper protocol on the GTX-III with each force component narrowed to ±7 N: the range of
# the GTX-III falsification benchmark (scripts/falsify_benchmark.sh; docs/measurements.md, "Not
# yet re-measured on the current robot", says what regenerates its figures).
name: falsify-gtx3-7N
description: paper protocol on the GTX-III, force components uniform in [-7, 7] N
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
