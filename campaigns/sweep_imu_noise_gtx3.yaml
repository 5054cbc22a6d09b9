# Survival of the paper's push protocol on the GTX-III against the IMU's white noise: the gyro's
# and the accelerometer's noise densities scaled together, from none to 16 times the spec's
# (8.7e-5 rad/s/√Hz and 3.9e-3 m/s²/√Hz). Every point runs the same 100 pushed episodes.
name: sweep-imu-noise-gtx3
description: the paper's push protocol on the GTX-III against the IMU noise densities (0 to 16x the spec's)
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
  - name: imu_noise_factor
    scale: true
    paths:
      - robot.multibody.imu.gyro_noise_density_radps_per_sqrtHz
      - robot.multibody.imu.accel_noise_density_mps2_per_sqrtHz
    values: [0.0, 1.0, 4.0, 8.0, 16.0]
