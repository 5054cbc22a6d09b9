#include "control/capture_step.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"

namespace gaitproof::control {
namespace {

bool Finite(const AxisPair& s) {
  return std::isfinite(s.x.x) && std::isfinite(s.x.v) && std::isfinite(s.y.x) &&
         std::isfinite(s.y.v);
}

// §5.2 steps 1–4 in the mirrored lateral frame (ỹ = λc_y, v̄ = λċ_y, s̃ = λs_y, Z̃ = λZ_y),
// which removes every sign case.
TimingCase LateralStepTime(const ControlParams& p, double y_m, double v_mps, double s_m,
                           double z_m, double dT_prev_s, double* dT_s) {
  const double C = p.gait.C;
  const lipm::AxisState rel{y_m - z_m, v_mps};  // about the ZMP
  const double X = s_m - z_m;
  const double energy = lipm::OrbitalEnergy(rel, 0.0, C);
  const bool crossing = (v_mps < 0.0 && energy > 0.0) || (v_mps < 0.0 && y_m < 0.0) ||
                        (y_m < 0.0 && energy < 0.0);
  if (crossing) return TimingCase::kCrossing;
  const std::optional<double> t_loc = lipm::TimeToLocation(rel, 0.0, C, X);
  if (t_loc && *t_loc > 0.0) {
    *dT_s = *t_loc;
    return TimingCase::kNormal;
  }
  const bool stalling = energy < -0.5 * C * C * X * X;
  const std::optional<double> t_apex = lipm::TimeToApex(rel, 0.0, C);
  if (stalling && t_apex && *t_apex > 0.0) {
    *dT_s = *t_apex;
    return TimingCase::kStalling;
  }
  // Stepping at once when no future root exists made NimbRo's stepping nervous; let the
  // previous estimate run out instead.
  *dT_s = dT_prev_s - p.period_s;
  return TimingCase::kDecay;
}

// §5.2 step 5 (NimbRo mgMaxComPositionX): the free sagittal pendulum must not run past ±x_max.
bool ApplySagittalBound(const ControlParams& p, const lipm::AxisState& x, double* dT_s) {
  const double x_max = p.limits.com_x_max_m;
  if (!(x_max > 0.0)) return false;
  if (std::abs(x.x) > x_max) {
    *dT_s = 0.0;
    return true;
  }
  const double direction = x.v != 0.0 ? std::copysign(1.0, x.v) : std::copysign(1.0, x.x);
  const std::optional<double> t = lipm::TimeToLocation(x, 0.0, p.gait.C, direction * x_max);
  if (t && *t > 0.0 && *t < *dT_s) {
    *dT_s = *t;
    return true;
  }
  return false;
}

// §5.2 step 6: the total support duration t_elapsed + dT within [T_min, T_max], and dT ≥ 0.
double ClampStepTime(const ControlParams& p, double t_elapsed_s, double dT_s) {
  const double hi = std::max(p.limits.step_time_s.hi - t_elapsed_s, 0.0);
  const double lo = std::min(std::max(p.limits.step_time_s.lo - t_elapsed_s, 0.0), hi);
  return std::clamp(dT_s, lo, hi);
}

}  // namespace

StepOutputs ComputeCaptureStep(const ControlParams& p, const ControlInput& in,
                               const StepOutputs& prev) {
  const GaitParameters& g = p.gait;
  const LimitsSpec& lim = p.limits;
  const double C = g.C;
  const double lambda = Lambda(in.support);
  StepOutputs out = prev;
  out.lateral_fall_risk = false;

  if (!Finite(in.com_A) || !std::isfinite(in.nominal_remaining_s) ||
      !std::isfinite(in.t_elapsed_s)) {
    out.timing = TimingCase::kNonFinite;
    out.lateral_fall_risk = true;
    out.time_to_step_s = ClampStepTime(p, in.t_elapsed_s, prev.time_to_step_s - p.period_s);
    if (!std::isfinite(out.time_to_step_s)) out.time_to_step_s = prev.time_to_step_s;
    return out;
  }

  const NominalGait nominal = ComputeNominalGait(g, in.v, in.support);
  const AxisPair& s = nominal.exchange;
  const AxisPair& c = in.com_A;
  const Compensations& on = p.compensation;
  // A compensation switched off holds its output at the nominal gait's value.
  const StepOutputs nominal_out = on.All() ? StepOutputs{} : NominalOutputs(p, in.v, in.support, in.nominal_remaining_s);

  // 1) Lateral ZMP offset Z_y (§5.1). Near T̆ = 0 the formula is singular: hold.
  const double T_nom_left = in.nominal_remaining_s;
  if (!on.zmp_y) {
    out.zmp_raw_A.y() = out.zmp_A.y() = nominal_out.zmp_A.y();
  } else if (T_nom_left > 0.0 && T_nom_left >= lim.t_eps_s) {
    out.zmp_raw_A.y() = lipm::ZmpToReach(c.y, C, s.y.x, T_nom_left);
    out.zmp_A.y() = lambda * lim.zmp_y_m.Clamp(lambda * out.zmp_raw_A.y());
  }
  const double z_y = out.zmp_A.y();

  // 2) Support-switching time dT (§5.2); switched off: the nominal remaining time T̆.
  double dT = prev.time_to_step_s;
  if (on.step_time) {
    out.timing = LateralStepTime(p, lambda * c.y.x, lambda * c.y.v, lambda * s.y.x, lambda * z_y,
                                 prev.time_to_step_s, &dT);
  } else {
    dT = nominal_out.time_to_step_s;
    out.timing = TimingCase::kPlanned;
  }
  if (out.timing == TimingCase::kCrossing) {
    // No lateral step of the swing leg can catch this; wait as long as allowed, keep the
    // footstep and sagittal outputs, and say so.
    out.lateral_fall_risk = true;
    out.time_to_step_s = ClampStepTime(p, in.t_elapsed_s, lim.step_time_s.hi - in.t_elapsed_s);
    return out;
  }
  if (on.step_time && ApplySagittalBound(p, c.x, &dT)) out.timing = TimingCase::kSagittalBound;
  dT = ClampStepTime(p, in.t_elapsed_s, dT);
  out.time_to_step_s = dT;

  // 3) Lateral end-of-step state and step width L_y (§5.3).
  out.end_state.y = lipm::Propagate(c.y, z_y, C, dT);

  // 4) Sagittal ZMP offset by the capture-point law, Eq. (S9) (§5.4); singular as dT → 0.
  if (!on.zmp_x) {
    out.zmp_raw_A.x() = out.zmp_A.x() = nominal_out.zmp_A.x();
  } else if (dT > 0.0 && dT >= lim.t_eps_s) {
    const double xi_desired = lipm::CapturePoint(s.x, C);
    const double xi = lipm::CapturePoint(c.x, C);
    out.zmp_raw_A.x() = lipm::CapturePointZmp(xi, xi_desired, C, dT);
    out.zmp_A.x() = lim.zmp_x_m.Clamp(out.zmp_raw_A.x());
  }

  // 5) Sagittal end-of-step state and step length L_x (§5.5).
  out.end_state.x = lipm::Propagate(c.x, out.zmp_A.x(), C, dT);

  const Vec2 step = FootPlacement(g, in.support, nominal.tau_s, out.end_state);
  out.step_A.y() = on.step_width ? lambda * lim.step_width_m.Clamp(lambda * step.y()) : nominal_out.step_A.y();
  out.step_A.x() = on.step_length ? std::clamp(step.x(), -lim.step_length_max_m, lim.step_length_max_m)
                                  : nominal_out.step_A.x();
  out.foot_from_com_A = out.step_A - Vec2(out.end_state.x.x, out.end_state.y.x);
  out.step_yaw_rad = NominalStepYaw(g, in.v, in.support);
  return out;
}

InitialState NominalInitialState(const GaitParameters& g, const VelocityCommand& v) {
  const AxisPair s = NominalStartState(g, v, Side::kRight);
  InitialState init;
  init.support = Side::kRight;
  init.com_A = Vec2(s.x.x, s.y.x);
  init.com_vel_A = Vec2(s.x.v, s.y.v);
  return init;
}

ControlInput MakeControlInput(const Feedback& fb, const StepClock& clock, const VelocityCommand& v) {
  ControlInput in;
  in.com_A.x = {fb.com_A.x(), fb.com_vel_A.x()};
  in.com_A.y = {fb.com_A.y(), fb.com_vel_A.y()};
  in.support = fb.support;
  in.nominal_remaining_s = clock.NominalRemainingS(fb.t_s);
  in.t_elapsed_s = clock.ElapsedS(fb.t_s);
  in.v = v;
  return in;
}

CaptureStepController::CaptureStepController(const ControllerOptions& options,
                                             const RobotSpec& spec)
    : params_(MakeControlParams(spec, options.period_s)) {
  if (!(options.period_s > 0.0)) throw InputError("controller: period_s must be positive");
  params_.compensation = options.compensation;
}

InitialState CaptureStepController::NominalStart(const VelocityCommand& v) const {
  return NominalInitialState(params_.gait, v);
}

void CaptureStepController::Reset(const Feedback& fb, const VelocityCommand& v) {
  const double step_time_s = ComputeNominalGait(params_.gait, v, fb.support).step_time_s;
  clock_.Reset(fb, step_time_s);
  prev_ = NominalOutputs(params_, v, fb.support, step_time_s);
}

StepCommand CaptureStepController::Update(const Feedback& fb, const VelocityCommand& v) {
  const double step_time_s = ComputeNominalGait(params_.gait, v, fb.support).step_time_s;
  if (clock_.Observe(fb, step_time_s))
    prev_ = NominalOutputs(params_, v, fb.support, clock_.NominalRemainingS(fb.t_s));
  const ControlInput in = MakeControlInput(fb, clock_, v);
  prev_ = ComputeCaptureStep(params_, in, prev_);
  clock_.RecordCommand(fb.t_s, prev_.time_to_step_s);
  return ToStepCommand(in, prev_);
}

}  // namespace gaitproof::control
