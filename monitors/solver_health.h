#pragma once
/// Monitor `solver_health` (docs/monitors.md §3.4): the plant's numerics must stay healthy.
///
/// A sample fails when Truth.solver != kOk, or when the Truth state is not finite even though
/// the plant reported kOk (then the status is taken as kNonFinite). The verdict latches on the
/// first failing sample: reason = SolverStatusName of that status, first_violation_s its time.
/// Margin convention (boolean requirement): +1 for a healthy sample, −1 for a failing one
/// (unit "1", char_scale 1), so the margin statistics of §4 still apply.
#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"

namespace gaitproof {

class SolverHealthMonitor final : public Monitor {
 public:
  SolverHealthMonitor(const Requirement& requirement, const RobotSpec& spec);
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) override;
  Verdict GetVerdict() const override;
  double LastMargin() const override { return tracker_.last(); }

  bool failed() const { return first_failure_ != SolverStatus::kOk; }
  SolverStatus first_failure() const { return first_failure_; }

 private:
  std::string requirement_id_;
  MarginTracker tracker_;
  SolverStatus first_failure_{SolverStatus::kOk};
};

}  // namespace gaitproof
