#include "core/monitor.h"

#include <cmath>

namespace gaitproof {

void MarginTracker::FillVerdict(Verdict* v) const {
  v->worst_margin = worst_;
  v->t_worst_s = t_worst_;
  v->first_violation_s = first_violation_;
  v->violation_duration_s = violation_s_;
  v->undefined_duration_s = undefined_s_;
  v->n_samples = n_;
  if (n_ == 0) {
    v->passed = false;
    if (v->reason.empty()) v->reason = "no defined samples";
  } else if (worst_ < 0.0) {
    v->passed = false;
  }
}

}  // namespace gaitproof
