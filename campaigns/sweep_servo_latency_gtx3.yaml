# Survival of the paper's push protocol on the GTX-III against the servo bus latency, from none to
# four times the spec's 8.5 ms (one 8 ms bus cycle + 0.5 ms status return). Every point runs the
# same 100 pushed episodes (common random numbers).
name: sweep-servo-latency-gtx3
description: the paper's push protocol on the GTX-III against the servo bus latency (0 to 4x the spec's)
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
  - name: servo_latency_s
    path: robot.multibody.servo.latency_s
    values: [0.0, 0.0085, 0.017, 0.0255, 0.034]
