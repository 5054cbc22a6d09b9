#include "control/open_loop.h"

#include <algorithm>
#include <cmath>

#include "control/capture_step.h"
#include "core/error.h"

namespace gaitproof::control {

StepOutputs ComputeOpenLoop(const ControlParams& p, const AnkleStrategy& ankle,
                            const ControlInput& in) {
  const GaitParameters& g = p.gait;
  const double C = g.C;
  const double lambda = Lambda(in.support);
  const double T_left = in.nominal_remaining_s;
  StepOutputs out = NominalOutputs(p, in.v, in.support, T_left);
  out.step_A.y() = lambda * p.limits.step_width_m.Clamp(lambda * out.step_A.y());
  out.step_A.x() =
      std::clamp(out.step_A.x(), -p.limits.step_length_max_m, p.limits.step_length_max_m);
  out.timing = TimingCase::kPlanned;
  if (!ankle.cp_tracking) return out;

  const AxisPair& s = ComputeNominalGait(g, in.v, in.support).exchange;
  // Planned CP: ξ_ref(t) = p_ref + (ξ_eos − p_ref) e^{C(t − T)} with p_ref = 0 and T − t = T̆.
  const double decay = std::exp(-C * T_left);
  const double xi_ref_x = lipm::CapturePoint(s.x, C) * decay;
  const double xi_ref_y = lipm::CapturePoint(s.y, C) * decay;
  const double gain = 1.0 + ankle.cp_gain;
  out.zmp_raw_A.x() = gain * (lipm::CapturePoint(in.com_A.x, C) - xi_ref_x);
  out.zmp_raw_A.y() = gain * (lipm::CapturePoint(in.com_A.y, C) - xi_ref_y);
  // A non-finite state leaves the ZMP at the ankle rather than sending NaN to the plant.
  if (!std::isfinite(out.zmp_raw_A.x()) || !std::isfinite(out.zmp_raw_A.y())) {
    out.timing = TimingCase::kNonFinite;
    return out;
  }
  out.zmp_A.x() = p.limits.zmp_x_m.Clamp(out.zmp_raw_A.x());
  out.zmp_A.y() = lambda * p.limits.zmp_y_m.Clamp(lambda * out.zmp_raw_A.y());
  return out;
}

OpenLoopController::OpenLoopController(const ControllerOptions& options, const RobotSpec& spec)
    : params_(MakeControlParams(spec, options.period_s)),
      ankle_{options.open_loop_cp_gain, options.open_loop_cp_tracking} {
  if (!(options.period_s > 0.0)) throw InputError("controller: period_s must be positive");
  if (!(options.open_loop_cp_gain > 0.0))
    throw InputError("controller: open_loop_cp_gain must be positive");
}

InitialState OpenLoopController::NominalStart(const VelocityCommand& v) const {
  return NominalInitialState(params_.gait, v);
}

void OpenLoopController::Reset(const Feedback& fb, const VelocityCommand& v) {
  clock_.Reset(fb, ComputeNominalGait(params_.gait, v, fb.support).step_time_s);
  last_ = StepOutputs{};
}

StepCommand OpenLoopController::Update(const Feedback& fb, const VelocityCommand& v) {
  clock_.Observe(fb, ComputeNominalGait(params_.gait, v, fb.support).step_time_s);
  const ControlInput in = MakeControlInput(fb, clock_, v);
  last_ = ComputeOpenLoop(params_, ankle_, in);
  clock_.RecordCommand(fb.t_s, last_.time_to_step_s);
  return ToStepCommand(in, last_);
}

}  // namespace gaitproof::control
