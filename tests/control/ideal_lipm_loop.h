#pragma once
// A test-local closed loop: a Controller against the exact LIPM stepped with lipm::Propagate
// (no plant library). It reproduces the plant semantics the controller is written for: each
// period the pivot is support ankle + zmp_A; when time_to_touchdown_s falls inside the period
// the support exchange happens at exactly that time (new foot at (L_x, L_y, ψ) in the old {A},
// λ flips, step_count increments, CoM state rotated into the new {A}); the remainder of the
// period pivots about the new ankle. Pushes are instantaneous velocity changes in {A}.
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "control/controller.h"
#include "core/lipm.h"
#include "core/robot_spec.h"

namespace gaitproof::control::testing {

struct VelocityKick {
  std::int64_t step{0};       ///< applied during the support phase with this step_count
  double t_in_step_s{0.3};    ///< at the first control tick at or after this time in the phase
  Vec2 dv_A{0.0, 0.0};        ///< velocity change in the support frame {A} [m/s]
};

struct LoopConfig {
  ControllerOptions options;
  VelocityCommand v;
  double duration_s{16.0};
  std::optional<VelocityKick> kick;
  /// The LIPM has no legs: call it a fall when the CoM is this far from the support ankle.
  double fall_distance_m{0.3};
};

/// One completed support phase.
struct StepRecord {
  Side support{Side::kRight};
  double t_start_s{0.0};
  double duration_s{0.0};
  Vec2 step_A{0.0, 0.0};       ///< the foothold the exchange used
  double yaw_rad{0.0};
  Vec2 com_start_A{0.0, 0.0};  ///< CoM state at the start of the phase
  Vec2 com_vel_start_A{0.0, 0.0};
  double max_abs_zmp_x_m{0.0};
  double max_abs_zmp_y_m{0.0};
  bool fall_risk{false};
};

struct LoopResult {
  std::vector<StepRecord> steps;   ///< completed phases
  bool fell{false};
  double t_end_s{0.0};
  bool all_commands_finite{true};
  bool any_fall_risk{false};
  Pose2 support_W;                 ///< final support-foot pose in {W}
  std::vector<Pose2> support_history;  ///< support-foot pose in {W} at the start of each phase
  std::vector<StepCommand> first_commands_after_exchange;
};

inline LoopResult RunIdealLipm(const LoopConfig& cfg, const RobotSpec& spec = RobotSpec{}) {
  const GaitParameters g = DeriveGait(spec);
  const double C = g.C;
  const double dt = cfg.options.period_s;
  std::unique_ptr<Controller> ctrl = MakeController(cfg.options, spec);
  const InitialState init = ctrl->NominalStart(cfg.v);

  lipm::AxisState x{init.com_A.x(), init.com_vel_A.x()};
  lipm::AxisState y{init.com_A.y(), init.com_vel_A.y()};
  Side support = init.support;
  std::int64_t step_count = 0;
  LoopResult r;
  StepRecord cur;
  cur.support = support;
  cur.com_start_A = init.com_A;
  cur.com_vel_start_A = init.com_vel_A;
  bool kick_pending = cfg.kick.has_value();
  bool just_exchanged = false;

  auto feedback = [&](double t) {
    Feedback fb;
    fb.t_s = t;
    fb.support = support;
    fb.step_count = step_count;
    fb.com_A = Vec2(x.x, y.x);
    fb.com_vel_A = Vec2(x.v, y.v);
    return fb;
  };
  ctrl->Reset(feedback(0.0), cfg.v);
  r.support_history.push_back(r.support_W);

  const auto n_ticks = static_cast<std::int64_t>(std::llround(cfg.duration_s / dt));
  for (std::int64_t k = 0; k < n_ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (kick_pending && step_count == cfg.kick->step && t - cur.t_start_s >= cfg.kick->t_in_step_s) {
      x.v += cfg.kick->dv_A.x();
      y.v += cfg.kick->dv_A.y();
      kick_pending = false;
    }
    const StepCommand cmd = ctrl->Update(feedback(t), cfg.v);
    const bool finite = std::isfinite(cmd.zmp_A.x()) && std::isfinite(cmd.zmp_A.y()) &&
                        std::isfinite(cmd.time_to_touchdown_s) && std::isfinite(cmd.step_A.x()) &&
                        std::isfinite(cmd.step_A.y()) && std::isfinite(cmd.step_yaw_rad);
    r.all_commands_finite = r.all_commands_finite && finite;
    if (just_exchanged) r.first_commands_after_exchange.push_back(cmd);
    just_exchanged = false;
    cur.max_abs_zmp_x_m = std::max(cur.max_abs_zmp_x_m, std::abs(cmd.zmp_A.x()));
    cur.max_abs_zmp_y_m = std::max(cur.max_abs_zmp_y_m, std::abs(cmd.zmp_A.y()));
    cur.fall_risk = cur.fall_risk || cmd.lateral_fall_risk;
    r.any_fall_risk = r.any_fall_risk || cmd.lateral_fall_risk;

    double remaining = dt;
    Vec2 pivot = cmd.zmp_A;
    if (cmd.time_to_touchdown_s <= dt) {
      const double t_td = std::max(cmd.time_to_touchdown_s, 0.0);
      x = lipm::Propagate(x, pivot.x(), C, t_td);
      y = lipm::Propagate(y, pivot.y(), C, t_td);
      const lipm::PlanarState n = lipm::ChangeSupportFrame(
          {Vec2(x.x, y.x), Vec2(x.v, y.v)}, cmd.step_A, cmd.step_yaw_rad);
      x = {n.pos.x(), n.vel.x()};
      y = {n.pos.y(), n.vel.y()};
      r.support_W.p_W = r.support_W.ToWorld(cmd.step_A);
      r.support_W.yaw_rad += cmd.step_yaw_rad;
      r.support_history.push_back(r.support_W);
      cur.duration_s = t + t_td - cur.t_start_s;
      cur.step_A = cmd.step_A;
      cur.yaw_rad = cmd.step_yaw_rad;
      r.steps.push_back(cur);
      support = Other(support);
      ++step_count;
      cur = StepRecord{};
      cur.support = support;
      cur.t_start_s = t + t_td;
      cur.com_start_A = n.pos;
      cur.com_vel_start_A = n.vel;
      just_exchanged = true;
      remaining = dt - t_td;
      pivot = Vec2(0.0, 0.0);
    }
    x = lipm::Propagate(x, pivot.x(), C, remaining);
    y = lipm::Propagate(y, pivot.y(), C, remaining);
    r.t_end_s = t + dt;
    const bool state_finite = std::isfinite(x.x) && std::isfinite(x.v) && std::isfinite(y.x) &&
                              std::isfinite(y.v);
    if (!state_finite || std::abs(x.x) > cfg.fall_distance_m || std::abs(y.x) > cfg.fall_distance_m) {
      r.fell = true;
      break;
    }
  }
  return r;
}

}  // namespace gaitproof::control::testing
