# stress_gtx3.yaml on plant gtx3_mujoco: the same robot software over MuJoCo's dynamics and
# contact (docs/plants.md §3), every other key unchanged (the pushes drawn from the Simbody
# plant's closed-loop envelope, as on gtx3), so that `gaitproof diff` pairs the runs.
name: stress-gtx3-mujoco
description: envelope-relative stress pushes on the GTX-III, closed-loop capture-step controller — on MuJoCo
plant: gtx3_mujoco
robot: ../../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 12.0, vx_mps: 0.0625, vy_mps: 0.0, vyaw_radps: 0.0}
duration_s: 12.0
episodes: 1000
seed: 3030
requirements: ../../spec/requirements/walking_gtx3.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 4.8, until_s: 7.2}
    impulse_envelope: {file: ../envelopes/gtx3_closed_loop.json, k: {uniform: [0.5, 1.5]}, phase: {uniform: [0, 0.75]}}
    direction_deg: {uniform: [0, 360]}
    pulse_s: 0.05
