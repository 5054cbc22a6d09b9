#pragma once
/// Monitor `capture_point_bounded` (docs/monitors.md §2.3, "The monitor"):
/// the capture point must stay inside the time-aware N-step capture region of the robot's
/// step limits, in the stance-ankle frame {A} of Truth.support.
///
///   Δt_1(t)  = max(T_min − t_since_exchange, 0)                         (§2.2, earliest touchdown)
///   margin(t) = BoxSignedDistance(I_N(λ; Δt_1), ξ_A) − safety_margin_m  [m]  (§2.3 box model)
///
/// with ξ = c + ċ/ω0 from Truth (ω0 = Truth.omega0_radps), the CoP box = the controller clamps,
/// step box = (±step_length_max_m, λ·L_y ∈ step_width_m), T_min = limits.step_time_s.lo and
/// N = Requirement.capture_steps (default 8, i.e. ∞). The plain fixed-delay radius is NOT the
/// requirement (it rejects nominal walking, §2.2). Samples with a non-finite ξ, ω0 ≤ 0 or a
/// non-finite stance pose are undefined.
/// Diagnostics (in the reason text, not the verdict): the worst isotropic margin
/// d_N(Δt_1) − |ξ_A| (the literature's number, r = CoP inscribed radius, l = step_length_max_m)
/// and the worst 0-step margin sd(ξ, support polygon) of §2.4.
/// Verdict: unit "m", char_scale = isotropic d_∞ at Δt_1 = T_min (§4); params r, l, Δt_s, T_min,
/// N and safety_margin_m are in the reason text.
#include <limits>

#include <tuple>

#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "monitors/capture_region.h"

namespace gaitproof {

class CapturePointBoundedMonitor final : public Monitor {
 public:
  /// The parameter struct it reads (registered with its kind, monitors/registry.h).
  using Parameters = std::tuple<CaptureRegionParameters>;
  CapturePointBoundedMonitor(const Requirement& requirement, const RobotSpec& spec);
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) override;
  Verdict GetVerdict() const override;
  double LastMargin() const override { return tracker_.last(); }
  /// The box margin of the last sample without the safety margin: cp_margin, the formula signal
  /// (for the default N).
  double LastUnshiftedMargin() const override { return last_box_margin_; }
  const double* LastUnshiftedMarginSource() const override { return &last_box_margin_; }

  /// The requirement margin (box model, minus safety_margin_m) of one sample; NaN if undefined.
  double Margin(const Truth& truth) const { return BoxMargin(truth) - safety_margin_m_; }
  /// The box margin of one sample without the safety margin; NaN if undefined.
  double BoxMargin(const Truth& truth) const;
  /// The isotropic diagnostic margin d_N(Δt_1) − |ξ_A| of one sample; NaN if undefined.
  double IsotropicMargin(const Truth& truth) const;
  /// The 0-step diagnostic margin sd(ξ_W, support polygon) of one sample; NaN if undefined.
  double ZeroStepMargin(const Truth& truth) const;

  const BoxCaptureLimits& limits() const { return limits_; }

 private:
  std::string requirement_id_;
  double safety_margin_m_;
  int n_steps_;
  FootSpec foot_;
  BoxCaptureLimits limits_;
  double char_scale_m_;
  MarginTracker tracker_;
  MarginTracker iso_tracker_;
  MarginTracker zero_step_tracker_;
  double last_box_margin_{std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace gaitproof
