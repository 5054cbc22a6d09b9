# GTX-III (Gan et al. 2025): physical, gait and limit parameters.
# Sources: the paper (mass, COM height, 0.8 s support switch, 0.1 m step width) and the
# reconstruction in controller.md section 10; foot and limits are proposals (gtx3.md 1.5).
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
