#include "control/step_law.h"

#include <algorithm>

namespace gaitproof::control {

ControlParams MakeControlParams(const RobotSpec& spec, double period_s) {
  ControlParams p;
  p.gait = DeriveGait(spec);
  p.limits = spec.limits;
  p.period_s = period_s;
  return p;
}

const char* TimingCaseName(TimingCase c) {
  switch (c) {
    case TimingCase::kNormal: return "normal";
    case TimingCase::kCrossing: return "crossing";
    case TimingCase::kStalling: return "stalling";
    case TimingCase::kDecay: return "decay";
    case TimingCase::kSagittalBound: return "sagittal_bound";
    case TimingCase::kPlanned: return "planned";
    case TimingCase::kNonFinite: return "non_finite";
  }
  return "unknown";
}

StepOutputs NominalOutputs(const ControlParams& p, const VelocityCommand& v, Side support,
                           double nominal_remaining_s) {
  const NominalGait n = ComputeNominalGait(p.gait, v, support);
  StepOutputs out;
  out.time_to_step_s = nominal_remaining_s > 0.0 ? nominal_remaining_s : 0.0;
  out.end_state = n.exchange;
  out.step_A = FootPlacement(p.gait, support, n.tau_s, n.exchange);
  out.foot_from_com_A = out.step_A - Vec2(n.exchange.x.x, n.exchange.y.x);
  out.step_yaw_rad = NominalStepYaw(p.gait, v, support);
  out.timing = TimingCase::kPlanned;
  return out;
}

StepCommand ToStepCommand(const ControlInput& in, const StepOutputs& out) {
  StepCommand c;
  c.support = in.support;
  c.zmp_A = out.zmp_A;
  c.time_to_touchdown_s = out.time_to_step_s;
  c.step_A = out.step_A;
  c.step_yaw_rad = out.step_yaw_rad;
  c.t_step_s = in.t_elapsed_s;
  c.nominal_remaining_s = in.nominal_remaining_s;
  c.lateral_fall_risk = out.lateral_fall_risk;
  return c;
}

void StepClock::Reset(const Feedback& fb, double step_time_s) {
  support_ = fb.support;
  step_count_ = fb.step_count;
  t_exchange_s_ = fb.t_s;
  step_time_s_ = step_time_s;
  have_command_ = false;
}

bool StepClock::Observe(const Feedback& fb, double step_time_s) {
  if (fb.support == support_ && fb.step_count == step_count_) return false;
  // The plant exchanges at exactly the commanded touchdown time when it falls inside the
  // period; resetting T̆ at the next feedback instead would add up to one period per step.
  // Half the elapsed interval of slack absorbs rounding in t_cmd + dT versus the plant's clock.
  const double t_predicted = t_command_s_ + command_touchdown_s_;
  const double slack_s = 0.5 * (fb.t_s - t_command_s_);
  const bool predicted = have_command_ && t_predicted >= t_command_s_ &&
                         t_predicted <= fb.t_s + slack_s;
  t_exchange_s_ = predicted ? std::min(t_predicted, fb.t_s) : fb.t_s;
  support_ = fb.support;
  step_count_ = fb.step_count;
  step_time_s_ = step_time_s;
  have_command_ = false;
  return true;
}

void StepClock::RecordCommand(double t_s, double time_to_touchdown_s) {
  have_command_ = true;
  t_command_s_ = t_s;
  command_touchdown_s_ = time_to_touchdown_s;
}

}  // namespace gaitproof::control
