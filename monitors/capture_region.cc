#include "monitors/capture_region.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace gaitproof {
namespace {

/// One axis of Step(I') of docs/monitors.md §2.3: the set of ICP offsets from which a step taken
/// after a delay with growth factor E lands the ICP inside I' of the next stance.
Interval StepInterval(const Interval& cop, const Interval& step, const Interval& next, double growth) {
  return {cop.lo + (next.lo + step.lo - cop.lo) / growth, cop.hi + (next.hi + step.hi - cop.hi) / growth};
}

Interval Hull(const Interval& a, const Interval& b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

/// The mirrored interval −I (a lateral interval seen from the other stance side).
Interval Mirror(const Interval& i) { return {-i.hi, -i.lo}; }

}  // namespace

double IsotropicCaptureRadius(int n_steps, double r_max_m, double l_max_m, double dt_first_s,
                              double dt_step_s, double omega0_radps) {
  GP_CHECK(n_steps >= 0 || n_steps == kInfiniteSteps, "n_steps must be >= 0 or kInfiniteSteps");
  GP_CHECK(dt_step_s > 0.0 && omega0_radps > 0.0, "need dt_step_s > 0 and omega0 > 0");
  if (n_steps == 0) return r_max_m;
  const double b = std::exp(-omega0_radps * dt_step_s);
  const double first = l_max_m * std::exp(-omega0_radps * std::max(dt_first_s, 0.0));
  if (n_steps == kInfiniteSteps) return r_max_m + first / (1.0 - b);
  double series = 1.0, bi = 1.0;
  for (int i = 1; i < n_steps; ++i) {
    bi *= b;
    series += bi;
  }
  return r_max_m + first * series;
}

BoxCaptureLimits BoxCaptureLimits::FromSpec(const RobotSpec& spec) {
  BoxCaptureLimits l;
  l.cop_x_m = spec.limits.zmp_x_m;
  l.cop_y_m = spec.limits.zmp_y_m;
  l.step_x_m = {-spec.limits.step_length_max_m, spec.limits.step_length_max_m};
  l.step_y_m = spec.limits.step_width_m;
  l.min_step_time_s = spec.limits.step_time_s.lo;
  return l;
}

double BoxCaptureLimits::CopInscribedRadius() const {
  return std::min({-cop_x_m.lo, cop_x_m.hi, -cop_y_m.lo, cop_y_m.hi});
}

CaptureBox BoxCaptureRegion(const BoxCaptureLimits& limits, Side support, int n_steps,
                            double dt_first_s, double omega0_radps) {
  GP_CHECK(n_steps >= 0, "n_steps must be >= 0, got " << n_steps);
  GP_CHECK(limits.min_step_time_s > 0.0 && omega0_radps > 0.0, "need T_min > 0 and omega0 > 0");
  // Work in mirrored lateral coordinates ỹ = λy, where the region is the same for both sides;
  // the next stance's region seen from the current stance is then the mirror image.
  const double growth_later = std::exp(omega0_radps * limits.min_step_time_s);
  Interval x = limits.cop_x_m, y = limits.cop_y_m;  // J_0, steps after the first
  CaptureBox box{x, y};
  if (n_steps > 0) {
    for (int k = 1; k < n_steps; ++k) {
      const Interval x_next = Hull(limits.cop_x_m, StepInterval(limits.cop_x_m, limits.step_x_m, x, growth_later));
      const Interval y_next =
          Hull(limits.cop_y_m, StepInterval(limits.cop_y_m, limits.step_y_m, Mirror(y), growth_later));
      x = x_next;
      y = y_next;
    }
    const double growth_first = std::exp(omega0_radps * std::max(dt_first_s, 0.0));
    box.x_m = Hull(limits.cop_x_m, StepInterval(limits.cop_x_m, limits.step_x_m, x, growth_first));
    box.y_m = Hull(limits.cop_y_m, StepInterval(limits.cop_y_m, limits.step_y_m, Mirror(y), growth_first));
  }
  if (support == Side::kLeft) box.y_m = Mirror(box.y_m);
  return box;
}

double BoxSignedDistance(const CaptureBox& box, const Vec2& p_A) {
  if (!AllFinite(p_A)) return std::numeric_limits<double>::quiet_NaN();
  const double below_x = box.x_m.lo - p_A.x(), above_x = p_A.x() - box.x_m.hi;
  const double below_y = box.y_m.lo - p_A.y(), above_y = p_A.y() - box.y_m.hi;
  const double out_x = std::max({below_x, above_x, 0.0});
  const double out_y = std::max({below_y, above_y, 0.0});
  if (out_x > 0.0 || out_y > 0.0) return -std::hypot(out_x, out_y);
  return std::min({-below_x, -above_x, -below_y, -above_y});
}

double FirstStepDelay(double min_step_time_s, double t_since_exchange_s) {
  return std::max(min_step_time_s - t_since_exchange_s, 0.0);
}

double BoxCaptureMargin(const BoxCaptureLimits& limits, Side support, int n_steps,
                        double t_since_exchange_s, const Vec2& xi_A, double omega0_radps) {
  const double dt_first = FirstStepDelay(limits.min_step_time_s, t_since_exchange_s);
  return BoxSignedDistance(BoxCaptureRegion(limits, support, n_steps, dt_first, omega0_radps), xi_A);
}

double ZeroStepCaptureMargin(const ConvexPolygon& support, const Vec2& xi) {
  return SignedDistance(support, xi);
}

}  // namespace gaitproof
