# The browser tests' episode (tests/browser/replay_pages.sh): the paper's protocol shortened to
# 4 s with one strong lateral push at 1.6 s, on the LIPM; push_lipm.yaml and push_gtx3.yaml differ
# in the plant only, so that `gaitproof diff` pairs them.
name: replay-push-lipm
description: replay page test, one strong lateral push
plant: lipm
robot: ../../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 4.0, vx_mps: 0.0625}
duration_s: 4.0
episodes: 2
seed: 11
requirements: ../../spec/requirements/walking.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 1.6}
    force_N: {x: {uniform: [2, 3]}, y: {uniform: [60, 61]}, z: {uniform: [0, 1]}}
    pulse_s: 0.1
