#include "monitors/solver_health.h"
#include "monitors/registry.h"

#include <sstream>

#include "monitors/truth_view.h"

namespace gaitproof {
namespace {
constexpr double kHealthyMargin = 1.0;
constexpr double kFailedMargin = -1.0;
}  // namespace

SolverHealthMonitor::SolverHealthMonitor(const Requirement& requirement, const RobotSpec&)
    : requirement_id_(requirement.id) {}

void SolverHealthMonitor::Observe(const Truth& truth, const StepCommand&, double dt_s) {
  SolverStatus status = truth.solver;
  if (status == SolverStatus::kOk && !TruthIsFinite(truth)) status = SolverStatus::kNonFinite;
  if (status != SolverStatus::kOk && first_failure_ == SolverStatus::kOk) first_failure_ = status;
  tracker_.Observe(truth.t_s, status == SolverStatus::kOk ? kHealthyMargin : kFailedMargin, dt_s);
}

Verdict SolverHealthMonitor::GetVerdict() const {
  Verdict v;
  v.requirement_id = requirement_id_;
  v.monitor = "solver_health";
  v.unit = "1";
  v.char_scale = 1.0;
  v.reason = failed() ? SolverStatusName(first_failure_) : "";
  if (tracker_.samples() == 0) v.reason = "no defined samples";
  tracker_.FillVerdict(&v);
  if (failed()) v.passed = false;
  return v;
}

GAITPROOF_REGISTER_MONITOR(SolverHealthMonitor, "solver_health", "solver_margin", "1");

}  // namespace gaitproof
