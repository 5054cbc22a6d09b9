#pragma once
/// Monitor `zmp_in_support_polygon` (docs/monitors.md §1): the ZMP must stay inside the support
/// polygon of the feet in contact.
///
///   margin(t) = sd(p_W, P_W) − safety_margin_m        [m, positive = inside]
///
/// p_W is Truth.zmp_W (the applied pivot on the LIPM, the COP on the multibody plant); P_W is
/// built from the *true* foot poses and contact flags (§1.1); sd is the exact signed Euclidean
/// distance of §1.2. A sample with zmp_valid false, g_eff ≤ 0 (flight), no foot in contact or
/// a non-finite ZMP is undefined: it adds to undefined_duration_s and is never a pass or a 0 (§1.3).
/// Verdict: unit "m", char_scale = r_in, the inscribed radius of the sole about the ankle (§4);
/// the reason text records safety_margin_m and how many samples the plant flagged zmp_saturated.
#include <limits>

#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"

namespace gaitproof {

class ZmpInSupportPolygonMonitor final : public Monitor {
 public:
  ZmpInSupportPolygonMonitor(const Requirement& requirement, const RobotSpec& spec);
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) override;
  Verdict GetVerdict() const override;
  double LastMargin() const override { return tracker_.last(); }
  /// sd(p_W, P_W) of the last sample (NaN when undefined): zmp_margin, the formula signal.
  double LastUnshiftedMargin() const override { return last_distance_; }
  const double* LastUnshiftedMarginSource() const override { return &last_distance_; }

  /// The requirement margin of one Truth sample (NaN when undefined). Stateless.
  double Margin(const Truth& truth) const { return Distance(truth) - safety_margin_m_; }
  /// sd(p_W, P_W) of one Truth sample, without the safety margin (NaN when undefined). Stateless.
  double Distance(const Truth& truth) const;

 private:
  std::string requirement_id_;
  double safety_margin_m_;
  FootSpec foot_;
  double char_scale_m_;
  MarginTracker tracker_;
  long saturated_samples_{0};
  double last_distance_{std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace gaitproof
