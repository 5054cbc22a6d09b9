#include "monitors/capture_point_bounded.h"
#include "monitors/registry.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "monitors/truth_view.h"

namespace gaitproof {

CapturePointBoundedMonitor::CapturePointBoundedMonitor(const Requirement& requirement, const RobotSpec& spec)
    : requirement_id_(requirement.id),
      safety_margin_m_(requirement.safety_margin_m),
      n_steps_(requirement.params.Get<CaptureRegionParameters>().capture_steps),
      foot_(spec.foot),
      limits_(BoxCaptureLimits::FromSpec(spec)),
      char_scale_m_(IsotropicCaptureRadius(kInfiniteSteps, limits_.CopInscribedRadius(),
                                           spec.limits.step_length_max_m, limits_.min_step_time_s,
                                           limits_.min_step_time_s, DeriveGait(spec).C)) {}

double CapturePointBoundedMonitor::BoxMargin(const Truth& truth) const {
  const Vec2 xi_A = CapturePointInStanceFrame(truth);
  if (!AllFinite(xi_A) || !std::isfinite(truth.t_since_exchange_s)) return std::numeric_limits<double>::quiet_NaN();
  return BoxCaptureMargin(limits_, truth.support, n_steps_, truth.t_since_exchange_s, xi_A, truth.omega0_radps);
}

double CapturePointBoundedMonitor::IsotropicMargin(const Truth& truth) const {
  const Vec2 xi_A = CapturePointInStanceFrame(truth);
  if (!AllFinite(xi_A) || !std::isfinite(truth.t_since_exchange_s)) return std::numeric_limits<double>::quiet_NaN();
  const double d = IsotropicCaptureRadius(n_steps_, limits_.CopInscribedRadius(), limits_.step_x_m.hi,
                                          FirstStepDelay(limits_.min_step_time_s, truth.t_since_exchange_s),
                                          limits_.min_step_time_s, truth.omega0_radps);
  return d - xi_A.norm();
}

double CapturePointBoundedMonitor::ZeroStepMargin(const Truth& truth) const {
  if (!(truth.omega0_radps > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return ZeroStepCaptureMargin(TruthSupportPolygon(foot_, truth), truth.CapturePointW());
}

void CapturePointBoundedMonitor::Observe(const Truth& truth, const StepCommand&, double dt_s) {
  last_box_margin_ = BoxMargin(truth);
  tracker_.Observe(truth.t_s, last_box_margin_ - safety_margin_m_, dt_s);
  iso_tracker_.Observe(truth.t_s, IsotropicMargin(truth), dt_s);
  zero_step_tracker_.Observe(truth.t_s, ZeroStepMargin(truth), dt_s);
}

Verdict CapturePointBoundedMonitor::GetVerdict() const {
  Verdict v;
  v.requirement_id = requirement_id_;
  v.monitor = "capture_point_bounded";
  v.unit = "m";
  v.char_scale = char_scale_m_;
  Verdict iso, zero;
  iso_tracker_.FillVerdict(&iso);
  zero_step_tracker_.FillVerdict(&zero);
  std::ostringstream os;
  os.precision(9);
  os << "params{model=box N=" << n_steps_ << " safety_margin_m=" << safety_margin_m_
     << " T_min_s=" << limits_.min_step_time_s << " dt_s_s=" << limits_.min_step_time_s
     << " cop_x_m=[" << limits_.cop_x_m.lo << "," << limits_.cop_x_m.hi << "] lambda_cop_y_m=["
     << limits_.cop_y_m.lo << "," << limits_.cop_y_m.hi << "] step_x_m=[" << limits_.step_x_m.lo << ","
     << limits_.step_x_m.hi << "] lambda_step_y_m=[" << limits_.step_y_m.lo << "," << limits_.step_y_m.hi
     << "] r_m=" << limits_.CopInscribedRadius() << " l_m=" << limits_.step_x_m.hi << "}"
     << " diagnostics{iso_worst_m=" << iso.worst_margin << " iso_t_worst_s=" << iso.t_worst_s
     << " zero_step_worst_m=" << zero.worst_margin << " zero_step_t_worst_s=" << zero.t_worst_s << "}";
  if (tracker_.samples() == 0) os << "; no defined samples";
  v.reason = os.str();
  tracker_.FillVerdict(&v);
  return v;
}

GAITPROOF_REGISTER_MONITOR(CapturePointBoundedMonitor, "capture_point_bounded", "cp_margin", "m");

}  // namespace gaitproof
