#pragma once
/// What a footstep-level control law reads and writes in one control cycle, shared by the
/// capture-step controller (capture_step.h) and the open-loop baseline (open_loop.h), and the
/// support-phase clock both use.
#include <cstdint>

#include "control/controller.h"
#include "control/nominal_gait.h"
#include "core/robot_spec.h"
#include "core/seam.h"

namespace gaitproof::control {

/// Fixed parameters of a control law: the derived gait constants, the clamps, and the control
/// period Δt [s] (used by the §5.2 decay case).
struct ControlParams {
  GaitParameters gait;
  LimitsSpec limits;
  double period_s{0.008};
  Compensations compensation;  ///< capture-step law: which outputs it computes (the others nominal)
};

ControlParams MakeControlParams(const RobotSpec& spec, double period_s);

/// The law's input for one cycle.
struct ControlInput {
  AxisPair com_A;                 ///< (c_x, ċ_x, c_y, ċ_y) in the current support frame {A}
  Side support{Side::kRight};     ///< λ
  double nominal_remaining_s{0};  ///< T̆: 2τ at the last exchange minus the time since; may be < 0
  double t_elapsed_s{0};          ///< time since the last support exchange
  VelocityCommand v;              ///< commanded velocity (limited by LimitVelocity inside)
};

/// Which branch of the step-time logic of docs/controller.md §5.2 produced dT.
enum class TimingCase : int {
  kNormal = 0,         ///< dT = t_loc > 0
  kCrossing = 1,       ///< CoM falls over the stance leg: dT = T_max − t_elapsed, outputs held
  kStalling = 2,       ///< the lateral apex lies beyond s_y: dT = t_apex
  kDecay = 3,          ///< no future root: dT = dT_prev − Δt
  kSagittalBound = 4,  ///< dT shortened by the optional sagittal CoM bound x_max
  kPlanned = 5,        ///< open-loop baseline: dT = planned remaining time
  kNonFinite = 6,      ///< the input state was not finite: previous outputs held
};
const char* TimingCaseName(TimingCase c);

/// The law's outputs for one cycle, all in the current {A}.
struct StepOutputs {
  Vec2 zmp_A{0.0, 0.0};        ///< (Z_x, Z_y) = (x_offset, y_offset), clamped [m]
  Vec2 zmp_raw_A{0.0, 0.0};    ///< the same before clamping (diagnostics) [m]
  double time_to_step_s{0.0};  ///< dT [s]
  Vec2 step_A{0.0, 0.0};       ///< (L_x, L_y): support ankle → next ankle, clamped [m]
  double step_yaw_rad{0.0};    ///< ψ of the next foot relative to the support foot [rad]
  Vec2 foot_from_com_A{0.0, 0.0};  ///< F = L − c' (docs/controller.md §12 #5) [m]
  AxisPair end_state;          ///< predicted end-of-step CoM state c' [m, m/s]
  TimingCase timing{TimingCase::kNormal};
  bool lateral_fall_risk{false};  ///< the §5.2 crossing case
};

/// The outputs of the undisturbed gait for support `support` with T̆ = nominal_remaining_s:
/// Z = 0, dT = T̆, L = the nominal footstep of the exchange state s (L_x = 2 s_x, L_y = 2 s_y),
/// ψ by NominalStepYaw. Used as the "previous outputs" at the start of each support phase.
StepOutputs NominalOutputs(const ControlParams& p, const VelocityCommand& v, Side support,
                           double nominal_remaining_s);

/// Packs outputs into the seam's StepCommand (with the diagnostic fields t_step_s,
/// nominal_remaining_s, lateral_fall_risk).
StepCommand ToStepCommand(const ControlInput& in, const StepOutputs& out);

/// The support-phase clock (docs/controller.md §5.6, §8 Step 1): detects the support exchange from
/// Feedback (support side or step count changed), keeps its time, and gives T̆ = T_reset −
/// (t − t_exchange) where T_reset = 2τ at that exchange. The exchange time is the one the last
/// command predicted (t_cmd + dT) when the feedback confirms it inside the elapsed period;
/// otherwise (a plant that detects touchdown itself) it is the feedback time.
class StepClock {
 public:
  /// Starts a support phase at fb.t_s with T̆ = step_time_s.
  void Reset(const Feedback& fb, double step_time_s);
  /// Returns true when `fb` shows a support exchange since the last call; the new phase's T̆
  /// is then reset to `step_time_s` at the estimated exchange time.
  bool Observe(const Feedback& fb, double step_time_s);
  /// Remembers the command sent at `t_s`, for the exchange-time estimate.
  void RecordCommand(double t_s, double time_to_touchdown_s);

  Side support() const { return support_; }
  double ElapsedS(double t_s) const { return t_s - t_exchange_s_; }
  double NominalRemainingS(double t_s) const { return step_time_s_ - ElapsedS(t_s); }

 private:
  Side support_{Side::kRight};
  std::int64_t step_count_{0};
  double t_exchange_s_{0.0};
  double step_time_s_{0.0};
  bool have_command_{false};
  double t_command_s_{0.0};
  double command_touchdown_s_{0.0};
};

}  // namespace gaitproof::control
