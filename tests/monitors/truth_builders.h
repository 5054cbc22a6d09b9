#pragma once
// Synthetic Truth for monitor tests: the nominal gait of docs/controller.md §10 on the exact LIPM
// (docs/monitors.md §2.3 trace), right stance, stance ankle at the origin, pivot at the ankle.
#include <cmath>

#include "core/lipm.h"
#include "core/seam.h"

namespace gaitproof::test {

constexpr double kZ0 = 0.256;
inline double Omega0() { return std::sqrt(9.81 / kZ0); }

/// Capture point at the support exchange, from docs/monitors.md §2.3.
inline Vec2 NominalXi0() { return Vec2(3.5588e-4, 7.0177e-4); }

/// Truth at time t after the exchange. The COM starts at the exchange location
/// (−s_x, β) = (−0.025, 0.05) with the velocity that puts ξ(0) at NominalXi0(), and follows
/// the closed-form LIPM about the ankle, so ξ(t) = ξ(0)·e^{ω0 t} exactly.
inline Truth NominalTruth(double t) {
  const double w = Omega0();
  const Vec2 c0(-0.025, 0.05);
  const Vec2 v0 = w * (NominalXi0() - c0);
  const lipm::AxisState x = lipm::Propagate({c0.x(), v0.x()}, 0.0, w, t);
  const lipm::AxisState y = lipm::Propagate({c0.y(), v0.y()}, 0.0, w, t);
  Truth tr;
  tr.t_s = t;
  tr.support = Side::kRight;
  tr.t_since_exchange_s = t;
  tr.feet[0].pose = Pose2{Vec2(0.0, 0.0), 0.0};
  tr.feet[0].in_contact = true;
  tr.feet[1].pose = Pose2{Vec2(0.0, 0.1), 0.0};
  tr.feet[1].in_contact = false;
  tr.com_W = Vec3(x.x, y.x, kZ0);
  tr.com_vel_W = Vec3(x.v, y.v, 0.0);
  tr.omega0_radps = w;
  tr.zmp_W = Vec2(0.0, 0.0);
  tr.zmp_valid = true;
  tr.g_eff_mps2 = 9.81;
  tr.tilt_rad = std::atan(Vec2(x.x, y.x).norm() / kZ0);
  tr.com_height_m = kZ0;
  return tr;
}

}  // namespace gaitproof::test
