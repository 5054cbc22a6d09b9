#pragma once
/// Closed-form linear inverted pendulum (controller.md §3, Eq. S2), one horizontal axis:
///   ẍ = C² (x − p)  with constant pivot p.
/// Shared by the controller (prediction) and the LIPM plant (its closed-form oracle and its
/// closed-form integrator), so the formula exists once.
#include <cmath>

namespace gaitproof::lipm {

/// Position and velocity of one axis.
struct AxisState {
  double x{0.0};
  double v{0.0};
};

/// Eq. S2: state after time t with constant pivot p and pendulum constant C.
///   x(t) − p = (x0 − p) cosh(Ct) + (v0/C) sinh(Ct)
///   v(t)     = (x0 − p) C sinh(Ct) + v0 cosh(Ct)
inline AxisState Propagate(const AxisState& s0, double p, double C, double t) {
  const double ch = std::cosh(C * t), sh = std::sinh(C * t);
  const double d = s0.x - p;
  return {p + d * ch + (s0.v / C) * sh, d * C * sh + s0.v * ch};
}

/// Capture point ξ = x + v/C.
inline double CapturePoint(const AxisState& s, double C) { return s.x + s.v / C; }

/// Orbital energy E = ½ v² − ½ C² (x − p)², conserved while p is constant.
inline double OrbitalEnergy(const AxisState& s, double p, double C) {
  const double d = s.x - p;
  return 0.5 * s.v * s.v - 0.5 * C * C * d * d;
}

}  // namespace gaitproof::lipm
