# What "walking correctly" means on the GTX-III multibody plant, with temporal tolerances
# (docs/requirements.md §7 gives every number with its evidence). On this plant the monitors'
# ZMP-01 and CP-01 (walking.yaml) fail in many walks that do not fall: around the support
# exchanges the centre of pressure comes within 5 mm of a sole edge, and after some exchanges the
# capture point leaves the N-step region (undisturbed, ZMP-01 fails in 7 of 100 forward walks and
# 70-99 of 100 in the other gaits, CP-01 in 49 of 100 lateral walks; docs/measurements.md §2).
# The formulas below tolerate the COP outside the support polygon and the capture point outside
# its region for a bounded time. The windows were chosen once, from the tolerance study
# (spec/requirements/gtx3_tolerance_study.yaml, same formula texts), by the rules of
# docs/requirements.md §7.2; they are not tuned to later campaigns. On the current robot those
# rules ask for less than these windows (docs/requirements.md §7.2).
confidence: 0.95
requirements:
  - {id: FALL-01, monitor: fall, max_failure_probability: 0.001}
  - {id: SOLVER-01, monitor: solver_health, max_failure_probability: 0.001}
  # The ZMP (COP) may be outside the support polygon for at most 48 ms at a time.
  - id: ZMP-03
    stl: "always (not historically[0,0.048] (zmp_margin < 0))"
    char_scale: 0.04
    max_failure_probability: 0.01
  # The capture point may be outside the time-aware 8-step capture region for at most 0.4 s at a
  # time, and never by more than 0.12 m (a fall can be over before a tolerance window ends).
  - id: CP-02
    stl: "always ((not historically[0,0.4] (cp_margin < 0)) and cp_margin >= -0.12)"
    char_scale: 0.026014
    max_failure_probability: 0.01
  # Within one nominal step (0.8 s) of the end of every push, the capture point is back inside the
  # capture region (margin 0.5, vacuous, in an episode without a push).
  - id: REC-01
    stl: "always ((push_active < 0.5 and once[0.008,0.008] push_active > 0.5) implies eventually[0,0.8] cp_margin >= 0)"
    char_scale: 0.026014
    max_failure_probability: 0.01
