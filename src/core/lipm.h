#pragma once
/// Closed-form linear inverted pendulum (docs/controller.md §3, Eq. S2), one horizontal axis:
///   ẍ = C² (x − p)  with constant pivot p.
/// Shared by the controller (prediction) and the LIPM plant (its closed-form oracle and its
/// closed-form integrator), so the formula exists once.
///
/// C is the pendulum constant sqrt(g/z0) [1/s] (the paper's C of Eq. 2 and ω0 of Eq. 1).
/// Positions in metres, velocities in m/s, times in seconds, all along one axis of {A}.
#include <cmath>
#include <optional>

#include "core/types.h"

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

/// Eq. (2f) (docs/controller.md §4): the time from the apex at distance α from the pivot to the
/// distance r, τ(r) = acosh(r/α)/C [s]. Precondition: r ≥ α > 0. Used by the gait design
/// (RobotSpec → GaitParameters) and by the controller's nominal gait.
inline double TimeFromApex(double r, double alpha, double C) { return std::acosh(r / alpha) / C; }

/// Capture point ξ = x + v/C.
inline double CapturePoint(const AxisState& s, double C) { return s.x + s.v / C; }

/// Orbital energy E = ½ v² − ½ C² (x − p)², conserved while p is constant.
inline double OrbitalEnergy(const AxisState& s, double p, double C) {
  const double d = s.x - p;
  return 0.5 * s.v * s.v - 0.5 * C * C * d * d;
}

/// Time t_loc at which the pendulum with pivot p reaches position X (docs/controller.md §3,
/// "time to reach a position"): with c1 = (x0 − p) + v0/C and c2 = (x0 − p) − v0/C,
///   t = (1/C) ln( X'/c1 + sqrt(X'²/c1² − c2/c1) ),   X' = X − p,
/// the "+" root (the later crossing). A negative result is a crossing in the past.
/// Returns nullopt when no real solution exists (c1 = 0, negative radicand, or a log
/// argument ≤ 0).
inline std::optional<double> TimeToLocation(const AxisState& s0, double p, double C, double X) {
  const double d0 = s0.x - p;
  const double c1 = d0 + s0.v / C, c2 = d0 - s0.v / C;
  if (c1 == 0.0) return std::nullopt;
  const double q = (X - p) / c1;
  const double radicand = q * q - c2 / c1;
  if (!(radicand >= 0.0)) return std::nullopt;
  const double arg = q + std::sqrt(radicand);
  if (!(arg > 0.0)) return std::nullopt;
  return std::log(arg) / C;
}

/// Time to the apex (v = 0) of the pendulum with pivot p: t_apex = ln(c2/c1)/(2C)
/// (docs/controller.md §3, "time to reach a velocity" with V = 0). Negative: the apex is past.
/// Returns nullopt unless c2/c1 > 0 (no apex: the pendulum passes over the pivot).
inline std::optional<double> TimeToApex(const AxisState& s0, double p, double C) {
  const double d0 = s0.x - p;
  const double c1 = d0 + s0.v / C, c2 = d0 - s0.v / C;
  if (c1 == 0.0) return std::nullopt;
  const double ratio = c2 / c1;
  if (!(ratio > 0.0)) return std::nullopt;
  return std::log(ratio) / (2.0 * C);
}

/// The constant pivot Z that brings the pendulum from s0 to position X at time T
/// (docs/controller.md §3, S2 solved for p; the consistent sign of §5.1):
///   Z = [x0 cosh(CT) + (v0/C) sinh(CT) − X] / [cosh(CT) − 1].
/// Precondition: T > 0 (the expression is singular as T → 0).
inline double ZmpToReach(const AxisState& s0, double C, double X, double T) {
  const double ch = std::cosh(C * T), sh = std::sinh(C * T);
  return (s0.x * ch + (s0.v / C) * sh - X) / (ch - 1.0);
}

/// Eq. (S9), Englsberger's end-of-step capture-point control: the constant pivot p that moves
/// the capture point from ξ to ξ_d in time T, from ξ(T) = p + (ξ − p) e^{CT}:
///   p = (ξ_d − b ξ)/(1 − b),   b = e^{CT}.
/// Precondition: T > 0 (singular as T → 0).
inline double CapturePointZmp(double xi, double xi_desired, double C, double T) {
  const double b = std::exp(C * T);
  return (xi_desired - b * xi) / (1.0 - b);
}

/// Distance from the CoM to a new pivot such that a CoM moving at velocity v (relative to
/// that pivot, starting now) comes to rest at distance `apex_distance` from it
/// (docs/controller.md §3 "pivot placement", NimbRo `origin(x, 0)`): sqrt(v²/C² + a²).
inline double PivotDistanceToApex(double v, double apex_distance, double C) {
  return std::sqrt(v * v / (C * C) + apex_distance * apex_distance);
}

/// Horizontal CoM state in one support frame.
struct PlanarState {
  Vec2 pos{0.0, 0.0};
  Vec2 vel{0.0, 0.0};
};

/// Support exchange (docs/controller.md §5.6): the new support foot lands at `foot_old` with yaw
/// `yaw_rad`, both in the old support frame {A}. The CoM state in the new {A} is
///   pos ← R(−ψ)(pos − L),   vel ← R(−ψ) vel.
inline PlanarState ChangeSupportFrame(const PlanarState& s_old, const Vec2& foot_old,
                                      double yaw_rad) {
  return {Rotate(-yaw_rad, s_old.pos - foot_old), Rotate(-yaw_rad, s_old.vel)};
}

}  // namespace gaitproof::lipm
