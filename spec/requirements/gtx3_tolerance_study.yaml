# The measurement set behind spec/requirements/walking_gtx3.yaml (docs/requirements.md §7): each
# requirement's worst margin is a statistic of the episode, so one run of a campaign with this set
# gives the distributions the tolerances are chosen from. Not a certification set: every
# threshold is 0 and the windows span the candidates.
#   Z<w>: min over t of the best ZMP margin in the window [t − w, t]  (a violation shorter than w is tolerated)
#   C<w>: the same for the capture-point margin
#   R<T>: the capture-point margin outside the pushes and the T seconds after each
#   REC<T>: at the end of each push, the best capture-point margin within T (0.5 in an episode without a push)
confidence: 0.95
requirements:
  - {id: FALL-01, monitor: fall, max_failure_probability: 0.001}
  - {id: SOLVER-01, monitor: solver_health, max_failure_probability: 0.001}
  - {id: Z0, stl: "always (zmp_margin >= 0)"}
  - {id: Z024, stl: "always (not historically[0,0.024] (zmp_margin < 0))"}
  - {id: Z048, stl: "always (not historically[0,0.048] (zmp_margin < 0))"}
  - {id: Z096, stl: "always (not historically[0,0.096] (zmp_margin < 0))"}
  - {id: Z144, stl: "always (not historically[0,0.144] (zmp_margin < 0))"}
  - {id: Z200, stl: "always (not historically[0,0.2] (zmp_margin < 0))"}
  - {id: C0, stl: "always (cp_margin >= 0)"}
  - {id: C048, stl: "always (not historically[0,0.048] (cp_margin < 0))"}
  - {id: C096, stl: "always (not historically[0,0.096] (cp_margin < 0))"}
  - {id: C200, stl: "always (not historically[0,0.2] (cp_margin < 0))"}
  - {id: C400, stl: "always (not historically[0,0.4] (cp_margin < 0))"}
  - {id: R400, stl: "always (cp_margin >= 0 or once[0,0.4] push_active > 0.5)"}
  - {id: R800, stl: "always (cp_margin >= 0 or once[0,0.8] push_active > 0.5)"}
  - {id: R1200, stl: "always (cp_margin >= 0 or once[0,1.2] push_active > 0.5)"}
  - {id: R800C096, stl: "always ((not historically[0,0.096] (cp_margin < 0)) or once[0,0.8] push_active > 0.5)"}
  - {id: REC400, stl: "always ((push_active < 0.5 and once[0.008,0.008] push_active > 0.5) implies eventually[0,0.4] cp_margin >= 0)"}
  - {id: REC800, stl: "always ((push_active < 0.5 and once[0.008,0.008] push_active > 0.5) implies eventually[0,0.8] cp_margin >= 0)"}
  - {id: REC1200, stl: "always ((push_active < 0.5 and once[0.008,0.008] push_active > 0.5) implies eventually[0,1.2] cp_margin >= 0)"}
  - {id: REC800H096, stl: "always ((push_active < 0.5 and once[0.008,0.008] push_active > 0.5) implies eventually[0,0.8] historically[0,0.096] cp_margin >= 0)"}
