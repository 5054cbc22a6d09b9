# A deliberately diverging campaign: in about a third of the episodes the ZMP command turns to
# NaN at 1.2 s. Those episodes must be recorded as solver_failure, the others complete.
name: faults-diverging-lipm
description: non-finite ZMP command in some episodes (solver_failure), the rest walk
plant: lipm
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 3.0, vx_mps: 0.0625}
duration_s: 3.0
episodes: 12
seed: 3
requirements: ../spec/requirements/walking.yaml
faults:
  - {channel: command.zmp, type: non_finite, probability: 0.35, trigger: {from_s: 1.2}}
