#pragma once
// Shared fixtures for the controller tests: the GTX-III parameters and test vectors
// of docs/controller.md §10, §11.
#include "control/step_law.h"
#include "core/robot_spec.h"

namespace gaitproof::control::testing {

/// The §11 tolerance for tabulated values (given to six decimals).
constexpr double kTvTol = 1.5e-6;

inline RobotSpec DefaultSpec() { return RobotSpec{}; }

inline ControlParams DefaultParams(double period_s = 0.008) {
  return MakeControlParams(DefaultSpec(), period_s);
}

inline AxisPair State(double cx, double vx, double cy, double vy) {
  AxisPair s;
  s.x = {cx, vx};
  s.y = {cy, vy};
  return s;
}

/// TV-4: the undisturbed orbit 0.3 s after the nominal start at v = (0.0625, 0), λ = +1.
inline AxisPair Tv4State() { return State(-0.002791154, 0.031388918, 0.009998920, -0.034071365); }

inline VelocityCommand Cmd(double vx, double vy, double vyaw = 0.0) {
  VelocityCommand v;
  v.vx_mps = vx;
  v.vy_mps = vy;
  v.vyaw_radps = vyaw;
  return v;
}

inline ControlInput Input(const AxisPair& c, Side support, double T_left, double t_elapsed,
                          const VelocityCommand& v) {
  ControlInput in;
  in.com_A = c;
  in.support = support;
  in.nominal_remaining_s = T_left;
  in.t_elapsed_s = t_elapsed;
  in.v = v;
  return in;
}

}  // namespace gaitproof::control::testing
