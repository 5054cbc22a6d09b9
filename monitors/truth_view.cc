#include "monitors/truth_view.h"

#include <cmath>
#include <limits>

namespace gaitproof {

ConvexPolygon TruthSupportPolygon(const FootSpec& foot, const Truth& truth) {
  return SupportPolygon(foot, {truth.feet[0].pose, truth.feet[1].pose},
                        {truth.feet[0].in_contact, truth.feet[1].in_contact});
}

bool TruthIsFinite(const Truth& truth) {
  bool ok = std::isfinite(truth.t_s) && std::isfinite(truth.t_since_exchange_s) &&
            AllFinite(truth.com_W) && AllFinite(truth.com_vel_W) && std::isfinite(truth.omega0_radps) &&
            std::isfinite(truth.g_eff_mps2) && std::isfinite(truth.tilt_rad) &&
            std::isfinite(truth.com_height_m);
  for (const FootTruth& f : truth.feet) ok = ok && AllFinite(f.pose.p_W) && std::isfinite(f.pose.yaw_rad);
  if (truth.zmp_valid) ok = ok && AllFinite(truth.zmp_W);
  return ok;
}

Vec2 CapturePointInStanceFrame(const Truth& truth) {
  if (!(truth.omega0_radps > 0.0)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return Vec2(nan, nan);
  }
  return truth.SupportFoot().pose.ToLocal(truth.CapturePointW());
}

}  // namespace gaitproof
