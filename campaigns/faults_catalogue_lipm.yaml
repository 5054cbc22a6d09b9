# Every fault type of the catalogue on the LIPM, through the engine's seam channels (the LIPM
# itself declares only push.com). Small values, so that most episodes still walk: the point is
# the evidence each fault leaves in params.faults (when it became active, how far it moved its
# signal) and the campaign's fault coverage.
name: faults-catalogue-lipm
description: each fault type once, on feedback.com, command.zmp, command.step and push.com
plant: lipm
lipm: {integrator: cvode}         # not the default ARKODE: its export is a test fixture made with CVODE
robot: ../spec/robots/gtx3.yaml
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 6.0, vx_mps: 0.0625}
duration_s: 6.0
episodes: 16
seed: 11
requirements: ../spec/requirements/walking.yaml
faults:
  # COM estimate: a 5 mm forward bias from 1 s to 2 s.
  - {channel: feedback.com, type: bias, offset: [0.005, 0.0, 0.0, 0.0], trigger: {from_s: 1.0, until_s: 2.0}}
  # velocity estimate scaled by 0.9..1.1 during step 3.
  - {channel: feedback.com, type: scale, factor: [1, 1, {uniform: [0.9, 1.1]}, {uniform: [0.9, 1.1]}], trigger: {step: 3}}
  # 1 mm / 5 mm/s estimate noise in single support, second half of every step after 2 s.
  - {channel: feedback.com, type: noise, std: [0.001, 0.001, 0.005, 0.005], trigger: {from_s: 2.0, support: single, phase: [0.5, 1.0]}}
  # the estimate arrives 16 ms late from 2.4 s to 3.2 s.
  - {channel: feedback.com, type: delay, delay_s: 0.016, trigger: {from_s: 2.4, until_s: 3.2}}
  # the estimate freezes for 24 ms at 3.3 s.
  - {channel: feedback.com, type: stuck, trigger: {from_s: 3.3, until_s: 3.324}}
  # the estimate is lost 25 % of every 40 ms period during step 5.
  - {channel: feedback.com, type: intermittent, period_s: 0.04, duty: 0.25, trigger: {step: 5}}
  # the ZMP command drops to zero for one tick at 4.0 s in half the episodes.
  - {channel: command.zmp, type: off, probability: 0.5, trigger: {from_s: 4.0, until_s: 4.008}}
  # the foothold command: 5 mm lateral bias in left support after 4.8 s.
  - {channel: command.step, type: bias, offset: [0.0, 0.005, 0.0], trigger: {from_s: 4.8, support: left}}
  # a half-sine push of 0.4 N·s toward a random azimuth, a quarter into step 4.
  - channel: push.com
    trigger: {step: 4, phase: [0.25, 1.0]}
    impulse_Ns: {uniform: [0.2, 0.4]}
    direction_deg: {uniform: [0, 360]}
    pulse_s: 0.1
    profile: half_sine
