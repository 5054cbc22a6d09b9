#pragma once
/// Inputs and closed-form solution of the LIPM with a constant external force, shared by the
/// plant's two integrators ("closed_form" and the CVODE right-hand side) so the model exists
/// once (lipm_plant.h states the model).
#include <cmath>

#include "core/lipm.h"
#include "core/types.h"

namespace gaitproof::lipm {

/// Constant inputs of one segment, in {W}:  c̈_W = omega_sq·(c_W − pivot_W) + accel_W.
struct SegmentInputs {
  double omega_sq{0.0};       ///< ω² = max(g_eff, 0)/z0 [1/s²]; 0 in flight
  Vec2 pivot_W{0.0, 0.0};     ///< applied pivot p_W [m]
  Vec2 accel_W{0.0, 0.0};     ///< horizontal push acceleration F_xy/m [m/s²]

  /// Bit-for-bit equality (decides whether CVODE may continue without a reinit).
  bool SameAs(const SegmentInputs& o) const {
    return omega_sq == o.omega_sq && pivot_W.x() == o.pivot_W.x() &&
           pivot_W.y() == o.pivot_W.y() && accel_W.x() == o.accel_W.x() &&
           accel_W.y() == o.accel_W.y();
  }
};

/// One axis of ẍ = ω²(x − p) + a over time t ≥ 0, constant p, a and ω² ≥ 0:
///   Eq. S2 (lipm::Propagate) plus the forced response
///   x += a (cosh ωt − 1)/ω² = a·2 sinh²(ωt/2)/ω²,   v += a sinh(ωt)/ω,
/// written with sinh(ωt/2) so that it stays accurate as ω → 0; ω² = 0 is the ballistic
///   x = x0 + v0 t + a t²/2,   v = v0 + a t.
inline AxisState PropagateForced(const AxisState& s0, double p, double a, double omega_sq,
                                 double t) {
  if (!(omega_sq > 0.0)) return {s0.x + s0.v * t + 0.5 * a * t * t, s0.v + a * t};
  const double omega = std::sqrt(omega_sq);
  AxisState s = Propagate(s0, p, omega, t);
  const double sh_half = std::sinh(0.5 * omega * t);
  s.x += a * 2.0 * sh_half * sh_half / omega_sq;
  s.v += a * std::sinh(omega * t) / omega;
  return s;
}

}  // namespace gaitproof::lipm
