#pragma once
/// The open-loop baseline ("open_loop"): the paper's Section 2 planner without the Section 3
/// compensation (docs/controller.md §3, "The open-loop baseline"). Footholds and step times stay
/// at the nominal gait; only the ZMP moves inside the support foot to track the planned
/// capture point (an ankle strategy), so a campaign can measure what the compensation buys.
#include <string>

#include "control/controller.h"
#include "control/step_law.h"

namespace gaitproof::control {

/// The ankle-strategy settings of the baseline (ControllerOptions::open_loop_cp_*).
struct AnkleStrategy {
  double cp_gain{1.0};     ///< k > 0: the CP error decays as ė = −ω0 k e
  bool cp_tracking{true};  ///< false: the ZMP stays at p_ref
};

/// One cycle of the baseline, a pure function:
///  * dT = max(T̆, 0), the planned remaining time (T̆ = 2τ at the exchange, counting down);
///  * L = the nominal footstep of Eq. (2) (L_x = 2 s_x, L_y = 2 s_y), clamped as in §9; ψ as in §7;
///  * ZMP per axis: p = p_ref + (1 + k)(ξ − ξ_ref) with p_ref = 0 (the ankle) and the planned
///    capture point ξ_ref = ξ_eos e^{−C T̆}, ξ_eos = s + ṡ/C (docs/controller.md §3, "The
///    open-loop baseline": the CP of the nominal orbit at the current time in the step); clamped
///    to the ZMP limits (λZ_y to limits.zmp_y_m). With cp_tracking false, p = p_ref.
/// lateral_fall_risk is always false: the baseline has no crossing logic.
StepOutputs ComputeOpenLoop(const ControlParams& p, const AnkleStrategy& ankle,
                            const ControlInput& in);

class OpenLoopController final : public Controller {
 public:
  OpenLoopController(const ControllerOptions& options, const RobotSpec& spec);

  std::string Name() const override { return "open_loop"; }
  InitialState NominalStart(const VelocityCommand& v) const override;
  void Reset(const Feedback& fb, const VelocityCommand& v) override;
  StepCommand Update(const Feedback& fb, const VelocityCommand& v) override;

  const StepOutputs& last_outputs() const { return last_; }

 private:
  ControlParams params_;
  AnkleStrategy ankle_;
  StepClock clock_;
  StepOutputs last_;
};

}  // namespace gaitproof::control
