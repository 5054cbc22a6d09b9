#pragma once
/// The paper's closed-loop disturbance controller (Section 3, Steps 1–5): the capture-step
/// controller of Missura & Behnke 2014 as reconstructed in docs/controller.md §5. Every control
/// cycle it computes the five compensation parameters in the paper's order
///   1) y_offset Z_y  2) step time dT  3) step width L_y  4) x_offset Z_x (Eq. S9)  5) L_x
/// from the CoM state in the support-ankle frame {A}.
#include <string>

#include "control/controller.h"
#include "control/step_law.h"

namespace gaitproof::control {

/// One cycle of the capture-step law (docs/controller.md §5.1–§5.5, §7), a pure function of its
/// arguments. `prev` are the outputs of the previous cycle of the same support phase (or
/// NominalOutputs at the start of a phase); they are held where §5 says to hold them.
///
/// 1. Z_y = [c_y ch(T̆) + (ċ_y/C) sh(T̆) − s_y]/[ch(T̆) − 1] (the consistent sign of §5.1, not the
///    transcribed one), λZ_y clamped to limits.zmp_y_m; held from `prev` when T̆ < T_eps.
/// 2. dT = t_loc of the lateral pendulum about Z_y to s_y, with the §5.2 cases: crossing →
///    dT = T_max − t_elapsed, Z_x, L, ψ held from `prev`, lateral_fall_risk set; stalling → t_apex;
///    no future root → dT_prev − Δt; then the optional sagittal bound (limits.com_x_max_m > 0)
///    and the total step time clamp t_elapsed + dT ∈ [T_min, T_max] (dT ≥ 0).
/// 3. L_y = c'_y + λ sqrt(ċ'_y²/C² + α²), λL_y clamped to limits.step_width_m.
/// 4. Z_x = (ξ_d − b ξ)/(1 − b), b = e^{C dT}, ξ_d = s_x + ṡ_x/C (Eq. S9), clamped to
///    limits.zmp_x_m; held from `prev` when dT < T_eps.
/// 5. L_x = c'_x + (ċ'_x/C) tanh(Cτ), |L_x| ≤ limits.step_length_max_m.
/// ψ = NominalStepYaw (opening step only). A non-finite input state returns `prev` with
/// timing kNonFinite and lateral_fall_risk set.
StepOutputs ComputeCaptureStep(const ControlParams& p, const ControlInput& in,
                               const StepOutputs& prev);

/// The stateful capture-step controller ("capture_step"): keeps the support-phase clock (T̆
/// reset to 2τ at each exchange) and the previous outputs, and calls ComputeCaptureStep.
class CaptureStepController final : public Controller {
 public:
  CaptureStepController(const ControllerOptions& options, const RobotSpec& spec);

  std::string Name() const override { return "capture_step"; }
  InitialState NominalStart(const VelocityCommand& v) const override;
  void Reset(const Feedback& fb, const VelocityCommand& v) override;
  StepCommand Update(const Feedback& fb, const VelocityCommand& v) override;

  /// The full outputs of the last Update (diagnostics: c', F, raw ZMP, timing case).
  const StepOutputs& last_outputs() const { return prev_; }

 private:
  ControlParams params_;
  StepClock clock_;
  StepOutputs prev_;
};

/// The nominal start-of-step state with the right foot supporting, as the plants' InitialState
/// (shared by both controllers).
InitialState NominalInitialState(const GaitParameters& g, const VelocityCommand& v);

/// The input of one cycle from feedback and the clock.
ControlInput MakeControlInput(const Feedback& fb, const StepClock& clock, const VelocityCommand& v);

}  // namespace gaitproof::control
