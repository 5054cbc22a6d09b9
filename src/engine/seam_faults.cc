#include "engine/seam_faults.h"

#include <utility>

namespace gaitproof {

void SeamFaults::Start(double nominal_step_s) {
  nominal_step_s_ = nominal_step_s;
  entries_.clear();
  any_ = {{false, false, false}};
}

void SeamFaults::Add(std::size_t fault, const EngineChannel& channel, const GaitCondition& gate, ChannelFault spec,
                     RandomStream noise) {
  entries_.push_back({fault, channel.seam, &gate, FaultSignal(std::move(spec), channel.dimension, fault, std::move(noise))});
  any_[static_cast<std::size_t>(channel.seam)] = true;
}

bool SeamFaults::Apply(Seam seam, double t_s, const Truth& truth, double* x) {
  bool acted = false;
  for (Entry& e : entries_) {
    if (e.seam != seam) continue;
    e.signal.Apply(t_s, x, e.gate->Holds(truth, nominal_step_s_));
    acted = acted || e.signal.active();
  }
  return acted;
}

void SeamFaults::ApplyToFeedback(double t_s, const Truth& truth, Feedback& fb) {
  if (!any_[static_cast<std::size_t>(Seam::kFeedbackCom)]) return;
  const Pose2& foot = truth.feet[FootIndex(fb.support)].pose;
  const Vec2 c_W = foot.ToWorld(fb.com_A), v_W = foot.DirToWorld(fb.com_vel_A);
  double x[4] = {c_W.x(), c_W.y(), v_W.x(), v_W.y()};
  if (Apply(Seam::kFeedbackCom, t_s, truth, x)) {
    fb.com_A = foot.ToLocal(Vec2(x[0], x[1]));
    fb.com_vel_A = foot.DirToLocal(Vec2(x[2], x[3]));
  }
}

void SeamFaults::ApplyToCommand(double t_s, const Truth& truth, StepCommand& cmd) {
  if (any_[static_cast<std::size_t>(Seam::kCommandZmp)]) {
    double x[2] = {cmd.zmp_A.x(), cmd.zmp_A.y()};
    if (Apply(Seam::kCommandZmp, t_s, truth, x)) cmd.zmp_A = Vec2(x[0], x[1]);
  }
  if (any_[static_cast<std::size_t>(Seam::kCommandStep)]) {
    double x[3] = {cmd.step_A.x(), cmd.step_A.y(), cmd.step_yaw_rad};
    if (Apply(Seam::kCommandStep, t_s, truth, x)) {
      cmd.step_A = Vec2(x[0], x[1]);
      cmd.step_yaw_rad = x[2];
    }
  }
}

const FaultSignal* SeamFaults::Signal(std::size_t fault) const {
  for (const Entry& e : entries_)
    if (e.fault == fault) return &e.signal;
  return nullptr;
}

}  // namespace gaitproof
