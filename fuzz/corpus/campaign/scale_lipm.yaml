# A short-episode LIPM campaign for measuring the engine at scale (memory flat in the number of
# episodes, store throughput): 0.5 s episodes with one push at 0.2 s. Not a robustness study.
#   /usr/bin/time -v ./build/src/cli/gaitproof run campaigns/scale_lipm.yaml --out DIR --quiet
name: scale-lipm
description: short LIPM episodes for engine scale measurements (memory, store throughput)
plant: lipm
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 0.5, vx_mps: 0.0625}
duration_s: 0.5
episodes: 100000
seed: 11
requirements: ../spec/requirements/walking.yaml
faults:
  - channel: push.com
    trigger: {at_s: 0.2}
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}
    pulse_s: 0.05
