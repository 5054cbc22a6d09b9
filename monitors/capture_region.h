#pragma once
/// N-step capture regions of the LIPM with a finite foot and step limits (docs/monitors.md §2,
/// after Koolen et al., IJRR 31(9) 2012, Eq. 26). Pure functions, allocation-free; shared by
/// the capture_point_bounded and fall monitors.
///
/// Frames: every region here is expressed in the stance-ankle frame {A} (x along the stance
/// foot, y left). Times in s, lengths in m, ω0 in 1/s.
#include "core/config.h"
#include "core/polygon.h"
#include "core/robot_spec.h"
#include "core/types.h"

namespace gaitproof {

/// The requirement keys of the box capture region, for every monitor that uses it
/// (capture_point_bounded, fall); the default is the docs/monitors.md recommendation.
struct CaptureRegionParameters {
  int capture_steps{8};  ///< N of the N-step box capture region (8 stands for ∞, docs/monitors.md §2.3)

  template <class A>
  void Visit(A& a) {
    a.Field("capture_steps", capture_steps, Range::Closed(0.0, 64.0));
  }
};

/// Pass as `n_steps` to IsotropicCaptureRadius for N = ∞ (closed form).
constexpr int kInfiniteSteps = -1;

/// Isotropic time-aware capture radius d_N(Δt_1) (docs/monitors.md §2.1, §2.2):
///   d_0 = r,   d_N(Δt_1) = r + l·e^{−ω0 Δt_1}·(1 + Σ_{i=1..N−1} b^i),  b = e^{−ω0 Δt_s},
///   d_∞(Δt_1) = r + l·e^{−ω0 Δt_1}/(1 − b).
/// With Δt_1 = Δt_s this is the fixed-delay Eq. 26 radius of §2.1. r_max_m: CoP reach about the
/// ankle; l_max_m: step reach; dt_first_s: delay of the first step (≥ 0); dt_step_s: minimum
/// step time of the later steps (> 0); n_steps ≥ 0 or kInfiniteSteps.
double IsotropicCaptureRadius(int n_steps, double r_max_m, double l_max_m, double dt_first_s,
                              double dt_step_s, double omega0_radps);

/// Limits of the per-axis box model (docs/monitors.md §2.3), relative to the stance ankle in {A}.
/// Lateral quantities are mirrored (they bound λ·Z_y and λ·L_y, as in docs/controller.md §2).
struct BoxCaptureLimits {
  Interval cop_x_m{-0.03, 0.03};     ///< Z_x
  Interval cop_y_m{-0.015, 0.015};   ///< λ·Z_y
  Interval step_x_m{-0.12, 0.12};    ///< L_x
  Interval step_y_m{0.06, 0.16};     ///< λ·L_y (no leg crossing)
  double min_step_time_s{0.4};       ///< Δt_s = T_min, the delay of every step after the first

  /// From the robot spec: the controller clamps (limits.zmp_*), the step limits
  /// (±step_length_max_m, step_width_m) and T_min = limits.step_time_s.lo.
  static BoxCaptureLimits FromSpec(const RobotSpec& spec);
  /// Radius of the largest disk about the ankle inside the CoP box (the isotropic r_max).
  double CopInscribedRadius() const;
};

/// An axis-aligned box in {A}, actual (not mirrored) coordinates.
struct CaptureBox {
  Interval x_m;
  Interval y_m;
};

/// The N-step capture region I_N(λ) of the box model (docs/monitors.md §2.3) for the stance side
/// `support`, first-step delay dt_first_s = Δt_1 (later steps Δt_s = min_step_time_s):
///   I_0 = CoP interval,  I_N(λ) = hull(I_0(λ) ∪ Step_{Δt_1}(I_{N−1}(−λ))),
///   Step(I' = [a', b']) = [c_− + (a' + s_− − c_−)/E, c_+ + (b' + s_+ − c_+)/E],  E = e^{ω0 Δt}.
/// The union is taken as the hull: stepping later than Δt sweeps the step interval continuously
/// back to I_0, so any gap between the two is capturable by waiting. Lateral step intervals
/// alternate with λ. n_steps ≥ 0 (8 stands for ∞, docs/monitors.md §2.3; b^8 < 3e-9).
CaptureBox BoxCaptureRegion(const BoxCaptureLimits& limits, Side support, int n_steps,
                            double dt_first_s, double omega0_radps);

/// Signed distance of p_A to the box: inside, min over axes of min(p − lo, hi − p) (exact);
/// outside, minus the Euclidean distance to the box. NaN if p_A is not finite.
double BoxSignedDistance(const CaptureBox& box, const Vec2& p_A);

/// The time-aware box capture margin of docs/monitors.md §2.3 (before any safety margin):
/// BoxSignedDistance(BoxCaptureRegion(limits, support, N, max(T_min − t_since_exchange, 0)), ξ_A).
double BoxCaptureMargin(const BoxCaptureLimits& limits, Side support, int n_steps,
                        double t_since_exchange_s, const Vec2& xi_A, double omega0_radps);

/// Δt_1 = max(T_min − t_since_exchange, 0): the earliest possible touchdown
/// (docs/monitors.md §2.2).
double FirstStepDelay(double min_step_time_s, double t_since_exchange_s);

/// The 0-step "capture point inside the support polygon" margin μ_0 = sd(ξ, P) of
/// docs/monitors.md §2.4 (a diagnostic; it fails every nominal step of the GTX-III gait). ξ in the
/// polygon's frame. NaN when the polygon is empty or ξ is not finite.
double ZeroStepCaptureMargin(const ConvexPolygon& support, const Vec2& xi);

}  // namespace gaitproof
