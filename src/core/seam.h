#pragma once
/// The seam between controller and plant (docs/architecture.md §1).
///
///   Controller --StepCommand--> Plant
///   Controller <--Feedback----- Plant
///
/// and Truth, which only the monitors read.
#include <array>
#include <cstdint>

#include "core/types.h"

namespace gaitproof {

/// Commanded walking velocity in the robot heading frame.
struct VelocityCommand {
  double vx_mps{0.0};       ///< forward
  double vy_mps{0.0};       ///< lateral (+ left)
  double vyaw_radps{0.0};   ///< turning rate (+ counter-clockwise seen from above)
};

/// What the controller reads: the (estimated) COM state in the current support frame {A}.
struct Feedback {
  double t_s{0.0};
  Side support{Side::kRight};    ///< current support side λ
  std::int64_t step_count{0};    ///< number of support exchanges since reset
  Vec2 com_A{0.0, 0.0};          ///< (c_x, c_y) in {A}, metres
  Vec2 com_vel_A{0.0, 0.0};      ///< (ċ_x, ċ_y) in {A}, m/s
};

/// What the controller commands: a footstep-level command in the current support frame {A}.
struct StepCommand {
  Side support{Side::kRight};    ///< the support side this command was computed for
  Vec2 zmp_A{0.0, 0.0};          ///< ZMP offset (x_offset, y_offset) in {A}, metres
  double time_to_touchdown_s{0.8};  ///< dT: time until the next support exchange
  Vec2 step_A{0.0, 0.1};         ///< next foothold (L_x, L_y) of the swing ankle in {A}
  double step_yaw_rad{0.0};      ///< ψ: yaw of the next foot relative to the support foot
  // The controller's own view, for traces and diagnostics only (plants ignore these):
  double t_step_s{0.0};          ///< time since the last support exchange
  double nominal_remaining_s{0.0};  ///< T̆: nominal remaining step time
  bool lateral_fall_risk{false};   ///< the "crossing" case of docs/controller.md §5.2
};

/// Numerical health of a plant.
enum class SolverStatus : int {
  kOk = 0,
  kFailure = 1,    ///< the integrator reported an error
  kNonFinite = 2,  ///< a NaN or Inf appeared in the state
};
const char* SolverStatusName(SolverStatus s);

/// One foot as the plant knows it (true pose).
struct FootTruth {
  Pose2 pose;              ///< ankle ground projection and yaw in {W}
  bool in_contact{false};  ///< from the plant's contact state (not the controller's phase)
};

/// Ground truth for monitors only. The controller never reads it.
struct Truth {
  double t_s{0.0};
  Side support{Side::kRight};      ///< stance side (in double support: the older stance foot)
  std::int64_t step_count{0};
  double t_since_exchange_s{0.0};  ///< time since the last support exchange
  std::array<FootTruth, 2> feet{}; ///< [0] right, [1] left
  Vec3 com_W{0.0, 0.0, 0.0};
  Vec3 com_vel_W{0.0, 0.0, 0.0};
  double omega0_radps{0.0};        ///< sqrt(g/z0) used for the capture point
  Vec2 zmp_W{0.0, 0.0};            ///< applied pivot (LIPM) or centre of pressure (multibody)
  bool zmp_valid{false};           ///< false in flight / when the normal force is too small
  bool zmp_saturated{false};       ///< the plant had to saturate the commanded ZMP to the sole
  double g_eff_mps2{9.81};         ///< effective gravity (g minus vertical push / m)
  double tilt_rad{0.0};            ///< torso tilt (multibody) or pendulum lean atan(|c−a|/z0) (LIPM)
  double com_height_m{0.0};        ///< COM height above the support ground
  bool non_foot_contact{false};    ///< any contact force > threshold on a non-foot body
  bool push_active{false};         ///< a push acted during the last control period (set by the engine, not the plant)
  SolverStatus solver{SolverStatus::kOk};

  /// Capture point ξ = c + ċ/ω0 in {W} (ground plane).
  Vec2 CapturePointW() const {
    return Vec2(com_W.x() + com_vel_W.x() / omega0_radps, com_W.y() + com_vel_W.y() / omega0_radps);
  }
  const FootTruth& SupportFoot() const { return feet[FootIndex(support)]; }
};

/// An external force through the COM (LIPM) or on the torso (multibody), constant over
/// [t_start_s, t_start_s + duration_s).
struct Push {
  double t_start_s{0.0};
  double duration_s{0.0};
  Vec3 force_W{0.0, 0.0, 0.0};  ///< newtons, in {W}
};

}  // namespace gaitproof
