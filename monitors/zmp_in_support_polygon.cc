#include "monitors/zmp_in_support_polygon.h"
#include "monitors/registry.h"

#include <algorithm>
#include <limits>
#include <sstream>

#include "monitors/truth_view.h"

namespace gaitproof {

ZmpInSupportPolygonMonitor::ZmpInSupportPolygonMonitor(const Requirement& requirement, const RobotSpec& spec)
    : requirement_id_(requirement.id),
      safety_margin_m_(requirement.safety_margin_m),
      foot_(spec.foot),
      char_scale_m_(std::min({-spec.foot.x_back(), spec.foot.x_front(), -spec.foot.y_right(), spec.foot.y_left()})) {}

double ZmpInSupportPolygonMonitor::Distance(const Truth& truth) const {
  // No ZMP exists without support: flight (g_eff ≤ 0) is the fall monitor's "support lost" (§1.3).
  if (!truth.zmp_valid || !(truth.g_eff_mps2 > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // SignedDistance is NaN for an empty polygon (no foot in contact) or a non-finite point.
  return SignedDistance(TruthSupportPolygon(foot_, truth), truth.zmp_W);
}

void ZmpInSupportPolygonMonitor::Observe(const Truth& truth, const StepCommand&, double dt_s) {
  if (truth.zmp_saturated) ++saturated_samples_;
  last_distance_ = Distance(truth);
  tracker_.Observe(truth.t_s, last_distance_ - safety_margin_m_, dt_s);
}

Verdict ZmpInSupportPolygonMonitor::GetVerdict() const {
  Verdict v;
  v.requirement_id = requirement_id_;
  v.monitor = "zmp_in_support_polygon";
  v.unit = "m";
  v.char_scale = char_scale_m_;
  std::ostringstream os;
  os.precision(9);
  os << "params{safety_margin_m=" << safety_margin_m_ << " r_in_m=" << char_scale_m_
     << "} zmp_saturated_samples=" << saturated_samples_;
  if (tracker_.samples() == 0) os << "; no defined samples";
  v.reason = os.str();
  tracker_.FillVerdict(&v);
  return v;
}

GAITPROOF_REGISTER_MONITOR(ZmpInSupportPolygonMonitor, "zmp_in_support_polygon", "zmp_margin", "m");

}  // namespace gaitproof
