name: sweep-scaled
plant: lipm
lipm: {integrator: closed_form}
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 8.0, vx_mps: 0.0625}
duration_s: 8.0
episodes: 4
seed: 3
requirements: ../spec/requirements/walking.yaml
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 1.6}
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: 0.0}
    pulse_s: 0.05
sweep:
  - {name: force_y, path: 'faults[0].force_N.y', scale: true, values: [0.5, 1.5]}
  - {path: robot.mass_kg, range: [4.3, 5.3], count: 3}
