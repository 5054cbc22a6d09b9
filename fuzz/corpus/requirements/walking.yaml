# What "walking correctly" means, as data: one requirement per monitor, with the failure
# probability a certification run must bound at the given one-sided confidence.
confidence: 0.95
requirements:
  - {id: ZMP-01, monitor: zmp_in_support_polygon, safety_margin_m: 0.005, max_failure_probability: 0.01}
  - {id: CP-01, monitor: capture_point_bounded, max_failure_probability: 0.01}
  - {id: FALL-01, monitor: fall, max_failure_probability: 0.001}
  - {id: SOLVER-01, monitor: solver_health, max_failure_probability: 0.001}
