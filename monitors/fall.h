#pragma once
/// Monitor `fall` (docs/monitors.md §3): a latched OK → FALLEN state machine with t_fall and
/// reason.
///
/// Criteria, each as a normalised margin μ (1 = nominal, 0 = at the threshold, < 0 = fallen):
///   tilt     μ_θ = 1 − θ/θ_fall                       θ = Truth.tilt_rad, θ_fall = fall_tilt_max_rad
///   height   μ_z = (z − f·z0)/((1 − f)·z0)             z = Truth.com_height_m, f = fall_com_height_fraction,
///                                                      z0 = RobotSpec.com_height_m (the LIPM reports z0)
///   support  μ_s = 1 − t_unsupported/t_flight          t_unsupported = Truth.t_s − start of the current
///                                                      unsupported window; unsupported ⇔ g_eff ≤ 0, or
///                                                      zmp_valid false, or no foot in contact;
///                                                      t_flight = flight_time_max_s
///   contact  μ_c = 1 without non-foot contact, 0 while a contact is being debounced, −1 once it
///                  has lasted ≥ non_foot_contact_min_samples consecutive samples AND spans
///                  ≥ non_foot_contact_min_duration_s (from its first to its latest sample)
///   non-finite state (TruthIsFinite false): a fall; the sample's margin is undefined.
/// The monitor margin is min(μ_θ, μ_z, μ_s, μ_c) (dimensionless, unit "1", char_scale 1), so
/// "fallen" ⇔ a margin < 0 or a non-finite state. On the first such sample FALLEN latches:
/// t_fall is that sample's time for tilt / height / non_finite and the *start* of the qualifying
/// window for support_lost / body_contact (§3.3); reason ∈ {tilt, height, support_lost,
/// body_contact, non_finite}. Afterwards Observe ignores samples (the verdict freezes at t_fall)
/// and Terminal() is true.
/// fall_predicted (§3.1, §3.3): the first sample time at which the time-aware box capture margin
/// (capture_point_bounded without safety margin, N = capture_steps) is < 0; reported by
/// fall_predicted_s() and in the reason text together with the lead time t_fall − t_pred.
/// Samples with ω0 ≤ 0 make no prediction.
#include <array>
#include <optional>
#include <tuple>

#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "monitors/capture_region.h"

namespace gaitproof {

/// The fall monitor's requirement keys (docs/monitors.md §1.3, §3); the defaults are the
/// docs/monitors.md recommendations for GTX-III.
struct FallParameters {
  double fall_tilt_max_rad{0.785398};   ///< θ_fall: tilt above this is a fall (45°, §3.2)
  double fall_com_height_fraction{0.6}; ///< COM height below this fraction of z0 is a fall (§3.2)
  double flight_time_max_s{0.05};       ///< t_flight: support lost for longer than this is a fall (§1.3)
  int non_foot_contact_min_samples{2};  ///< debounce: consecutive samples of non-foot contact (§3.3)
  double non_foot_contact_min_duration_s{0.005};  ///< debounce: and at least this long (§3.3)

  template <class A>
  void Visit(A& a) {
    a.Field("fall_tilt_max_rad", fall_tilt_max_rad, Range::Open(0.0, 3.141592653589793));
    a.Field("fall_com_height_fraction", fall_com_height_fraction, Range::Open(0.0, 1.0));
    a.Field("flight_time_max_s", flight_time_max_s, Range::Positive());
    a.Field("non_foot_contact_min_samples", non_foot_contact_min_samples, Range::AtLeast(1.0));
    a.Field("non_foot_contact_min_duration_s", non_foot_contact_min_duration_s, Range::NonNegative());
  }
};

class FallMonitor final : public Monitor {
 public:
  /// The parameter structs it reads (registered with its kind, monitors/registry.h).
  using Parameters = std::tuple<CaptureRegionParameters, FallParameters>;

  enum class Reason : int { kNone = 0, kTilt, kHeight, kSupportLost, kBodyContact, kNonFinite };
  static const char* ReasonName(Reason r);

  /// Criterion margins of one sample, in the order tilt, height, support, contact.
  using CriterionMargins = std::array<double, 4>;

  FallMonitor(const Requirement& requirement, const RobotSpec& spec);
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) override;
  Verdict GetVerdict() const override;
  double LastMargin() const override { return tracker_.last(); }
  bool Terminal() const override { return fallen(); }
  bool DetectsFall() const override { return true; }

  bool fallen() const { return reason_ != Reason::kNone; }
  Reason reason() const { return reason_; }
  std::optional<double> t_fall_s() const { return t_fall_s_; }
  std::optional<double> fall_predicted_s() const { return t_predicted_s_; }
  /// The criterion margins recorded at t_fall (the sample on which FALLEN latched).
  const CriterionMargins& margins_at_fall() const { return margins_at_fall_; }

 private:
  std::string requirement_id_;
  double tilt_max_rad_;
  double height_fraction_;
  double z_nominal_m_;
  double flight_time_max_s_;
  int contact_min_samples_;
  double contact_min_duration_s_;
  int capture_steps_;
  BoxCaptureLimits capture_limits_;
  FootSpec foot_;

  MarginTracker tracker_;
  Reason reason_{Reason::kNone};
  std::optional<double> t_fall_s_;
  std::optional<double> t_predicted_s_;
  CriterionMargins margins_at_fall_{};
  std::optional<double> unsupported_since_s_;
  std::optional<double> contact_since_s_;
  int contact_samples_{0};
};

}  // namespace gaitproof
