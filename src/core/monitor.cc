#include "core/monitor.h"

#include <cmath>

namespace gaitproof {

void MarginTracker::Observe(double t_s, double margin, double dt_s) {
  last_ = margin;
  if (std::isnan(margin)) {
    undefined_s_ += dt_s;
    return;
  }
  ++n_;
  if (margin < worst_) {
    worst_ = margin;
    t_worst_ = t_s;
  }
  if (margin < 0.0) {
    violation_s_ += dt_s;
    if (!first_violation_) first_violation_ = t_s;
  }
}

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
