#include "monitors/fall.h"
#include "monitors/registry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "monitors/truth_view.h"

namespace gaitproof {
namespace {
// Discrete criterion levels on the normalised scale (see fall.h).
constexpr double kCriterionClear = 1.0;
constexpr double kCriterionPending = 0.0;
constexpr double kCriterionViolated = -1.0;
}  // namespace

const char* FallMonitor::ReasonName(Reason r) {
  switch (r) {
    case Reason::kNone: return "none";
    case Reason::kTilt: return "tilt";
    case Reason::kHeight: return "height";
    case Reason::kSupportLost: return "support_lost";
    case Reason::kBodyContact: return "body_contact";
    case Reason::kNonFinite: return "non_finite";
  }
  return "unknown";
}

FallMonitor::FallMonitor(const Requirement& requirement, const RobotSpec& spec)
    : requirement_id_(requirement.id),
      tilt_max_rad_(requirement.params.Get<FallParameters>().fall_tilt_max_rad),
      height_fraction_(requirement.params.Get<FallParameters>().fall_com_height_fraction),
      z_nominal_m_(spec.com_height_m),
      flight_time_max_s_(requirement.params.Get<FallParameters>().flight_time_max_s),
      contact_min_samples_(requirement.params.Get<FallParameters>().non_foot_contact_min_samples),
      contact_min_duration_s_(requirement.params.Get<FallParameters>().non_foot_contact_min_duration_s),
      capture_steps_(requirement.params.Get<CaptureRegionParameters>().capture_steps),
      capture_limits_(BoxCaptureLimits::FromSpec(spec)),
      foot_(spec.foot) {}

void FallMonitor::Observe(const Truth& truth, const StepCommand&, double dt_s) {
  if (fallen()) return;  // latched: the verdict freezes at t_fall (docs/monitors.md §3.3)
  const double t = truth.t_s;

  if (!TruthIsFinite(truth)) {
    tracker_.ObserveUndefined(dt_s);
    reason_ = Reason::kNonFinite;
    t_fall_s_ = t;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    margins_at_fall_ = {nan, nan, nan, nan};
    return;
  }

  // Prediction: the capture region (time-aware, box model) no longer contains ξ.
  if (!t_predicted_s_ && truth.omega0_radps > 0.0) {
    const double capture = BoxCaptureMargin(capture_limits_, truth.support, capture_steps_, truth.t_since_exchange_s,
                                            CapturePointInStanceFrame(truth), truth.omega0_radps);
    if (capture < 0.0) t_predicted_s_ = t;
  }

  const bool supported = truth.g_eff_mps2 > 0.0 && truth.zmp_valid &&
                         (truth.feet[0].in_contact || truth.feet[1].in_contact);
  if (supported) {
    unsupported_since_s_.reset();
  } else if (!unsupported_since_s_) {
    unsupported_since_s_ = t;
  }
  if (truth.non_foot_contact) {
    if (!contact_since_s_) {
      contact_since_s_ = t;
      contact_samples_ = 0;
    }
    ++contact_samples_;
  } else {
    contact_since_s_.reset();
    contact_samples_ = 0;
  }

  CriterionMargins mu;
  mu[0] = 1.0 - truth.tilt_rad / tilt_max_rad_;
  mu[1] = (truth.com_height_m - height_fraction_ * z_nominal_m_) / ((1.0 - height_fraction_) * z_nominal_m_);
  mu[2] = unsupported_since_s_ ? 1.0 - (t - *unsupported_since_s_) / flight_time_max_s_ : kCriterionClear;
  if (!contact_since_s_) {
    mu[3] = kCriterionClear;
  } else {
    const bool qualified =
        contact_samples_ >= contact_min_samples_ && (t - *contact_since_s_) >= contact_min_duration_s_;
    mu[3] = qualified ? kCriterionViolated : kCriterionPending;
  }
  const double margin = std::min({mu[0], mu[1], mu[2], mu[3]});
  tracker_.Observe(t, margin, dt_s);
  if (!(margin < 0.0)) return;

  // The first violated criterion in the order tilt, height, support, contact names the fall.
  margins_at_fall_ = mu;
  if (mu[0] < 0.0) {
    reason_ = Reason::kTilt;
    t_fall_s_ = t;
  } else if (mu[1] < 0.0) {
    reason_ = Reason::kHeight;
    t_fall_s_ = t;
  } else if (mu[2] < 0.0) {
    reason_ = Reason::kSupportLost;
    t_fall_s_ = *unsupported_since_s_;
  } else {
    reason_ = Reason::kBodyContact;
    t_fall_s_ = *contact_since_s_;
  }
}

Verdict FallMonitor::GetVerdict() const {
  Verdict v;
  v.requirement_id = requirement_id_;
  v.monitor = "fall";
  v.unit = "1";
  v.char_scale = 1.0;
  std::ostringstream os;
  os.precision(9);
  if (fallen()) {
    os << "fallen reason=" << ReasonName(reason_) << " t_fall_s=" << *t_fall_s_ << " margins_at_fall{tilt="
       << margins_at_fall_[0] << " height=" << margins_at_fall_[1] << " support=" << margins_at_fall_[2]
       << " contact=" << margins_at_fall_[3] << "}";
  } else {
    os << "ok";
  }
  if (t_predicted_s_) {
    os << "; fall_predicted_s=" << *t_predicted_s_;
    if (t_fall_s_) os << " lead_time_s=" << (*t_fall_s_ - *t_predicted_s_);
  } else {
    os << "; fall_predicted_s=none";
  }
  os << "; params{tilt_max_rad=" << tilt_max_rad_ << " com_height_fraction=" << height_fraction_
     << " z0_m=" << z_nominal_m_ << " flight_time_max_s=" << flight_time_max_s_
     << " non_foot_contact_min_samples=" << contact_min_samples_
     << " non_foot_contact_min_duration_s=" << contact_min_duration_s_ << " capture_steps=" << capture_steps_
     << " T_min_s=" << capture_limits_.min_step_time_s << "}";
  if (tracker_.samples() == 0) os << "; no defined samples";
  v.reason = os.str();
  tracker_.FillVerdict(&v);
  if (fallen()) v.passed = false;
  return v;
}

GAITPROOF_REGISTER_MONITOR(FallMonitor, "fall", "fall_margin", "1");

}  // namespace gaitproof
