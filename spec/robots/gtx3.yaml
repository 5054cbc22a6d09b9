# GTX-III (Gan et al. 2025): physical, gait and limit parameters.
# Sources: the paper (mass, COM height, 0.8 s support switch, 0.1 m step width) and the
# reconstruction in docs/controller.md §10; foot and limits are proposals (docs/plants.md §2.2).
name: gtx3
mass_kg: 4.8
com_height_m: 0.256
gravity_mps2: 9.81
foot:
  length_m: 0.14
  width_m: 0.08
  ankle_forward_of_centre_m: 0.01
gait:
  step_time_s: 0.8          # nominal support-switch interval (one step)
  beta_m: 0.05              # half of the 0.1 m step width
  delta_m: 0.075            # lateral exchange location at the maximum lateral speed
  vx_max_mps: 0.125         # 0.10 m per 0.8 s step
  vyaw_max_radps: 0.1875    # the opening step yaws by step_yaw_max_rad at this rate
  pendulum_constant_radps: 0   # 0: geometric sqrt(g / com_height_m)
limits:
  zmp_x_m: [-0.03, 0.03]
  zmp_y_m: [-0.015, 0.015]  # on lambda * Z_y
  step_width_m: [0.06, 0.16]   # on lambda * L_y
  step_length_max_m: 0.12
  step_time_s: [0.4, 1.2]
  t_eps_s: 0.02
  step_yaw_max_rad: 0.3
  com_x_max_m: 0            # 0: the optional sagittal timing bound is off
multibody:                  # the Simbody plant (plants/gtx3); every key has a default in plants/gtx3/multibody_spec.h
  urdf: plants/gtx3/gtx3.urdf
  control_period_s: 0.008
  servo:
    kp_Nm_per_rad: 30.9     # 21.1 (XM430) x 6.0/4.1 for MX-64
    kd_Nms_per_rad: 1.1
    stall_torque_Nm: 6.0
    no_load_speed_radps: 6.6
    coulomb_friction_Nm: 0.03
    coulomb_velocity_radps: 0.01
    backlash_rad: 0.00576   # 0.33 deg peak to peak
    encoder_counts_per_rev: 4096
    latency_s: 0.0085       # one 8 ms bus cycle + 0.5 ms status return
    armature_kgm2: 0.045
    gear_ratio: 200
    rotor_mass_kg: 0.005
    # joint_space: J_a on the joint's diagonal of the mass matrix (the geared rotor's N -> inf
    # limit; needs the semi_implicit stepper). geared_rotor is the reference model (a rotor body
    # per joint; needs one of Simbody's integrators, slow); link_inertia distorts the body
    # dynamics; none is stiff.
    armature_model: joint_space
  imu:
    rate_hz: 500
    gyro_noise_density_radps_per_sqrtHz: 8.7e-5
    accel_noise_density_mps2_per_sqrtHz: 3.9e-3
    gyro_bias_sigma_radps: 0.00873
    accel_bias_sigma_mps2: 0.02
    gyro_bias_walk_radps_per_sqrts: 2.0e-6
    accel_bias_walk_mps2_per_sqrts: 1.0e-4
  contact:
    stiffness_Pa: 1.0e7
    dissipation_s_per_m: 1.5
    static_friction: 0.9
    dynamic_friction: 0.8
    viscous_friction_s_per_m: 0.0
    transition_velocity_mps: 0.01
  integrator:
    # semi_implicit: fixed 1 ms steps, linearly implicit in the servo and contact laws
    # (plants/gtx3/multibody.h); cpodes with geared_rotor is the reference it is tested against.
    method: semi_implicit
    step_s: 0.001
    accuracy: 1.0e-3        # the error-controlled integrators (cpodes, rkm, rk3, see2) only
  pattern:
    com_height_m: 0.225                 # walking posture: the whole-body COM height the IK holds with bent knees (docs/plants.md §2.6)
    lift_height_m: 0.025
    com_correction_gain: 0.01           # adaptation blend of the model state towards the estimate, per tick
    com_velocity_correction_gain: 0.01
    command_preview_s: 0.008            # joint commands for the COM reference this far ahead: aimed at their arrival after the 8.5 ms bus latency
    torque_feedforward_gain: 1.0        # inverse servo model: static torques / Kp
    dynamic_feedforward_gain: 1.0       # ... and (J_a q'' + Kd q' + friction) / Kp
    heading_gain: 1.0                   # heading hold: footholds yawed against the estimated heading error (docs/plants.md §2.6)
    heading_max_correction_rad: 0.05    # the heading hold's largest foothold yaw correction per step
    touchdown_depth_m: 0.005         # the landing foot is commanded this far below the ground: it is loaded by the exchange
    touchdown_ramp_phase: 0.02          # depth blended in over the last 2 % of the swing, so the foot is pressed only as the exchange comes
  estimator:
    accel_compensation_gain: 1.0   # the accelerometer less the planned COM acceleration before the attitude filter (noise-free forward walk: COM error at most 1.4 mm, docs/measurements.md §2)
    mahony_ki_radps2: 0.25         # gyro bias integrator gain, critically damped with Kp 1
    preview_s: 0.02
    feedback: model_blend   # the controller reads the blended model state (docs/plants.md §2.7)
    min_swing_phase: 0.98   # touchdown accepted from this swing phase on (docs/plants.md §2.7)
    touchdown_height_m: 0.002
