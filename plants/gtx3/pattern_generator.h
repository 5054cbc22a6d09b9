#pragma once
/// Pattern generator and whole-body-COM IK of the GTX-III robot software (docs/plants.md
/// §2.6). Every control tick it turns the StepCommand into joint position commands:
///   * COM reference r: the LIPM r̈ = ω²(r − Z) about the commanded pivot Z (clamped to the
///     sole), integrated in closed form over the tick, pulled towards the estimate by k_c;
///   * swing foot: a quintic in x, y, yaw re-planned each tick from its current (p, v, a) to the
///     foothold (L, ψ) at dT, and a lift bump h·64s³(1 − s)³ over the swing phase s;
///   * pelvis: upright, yaw = mean of the foot yaws, placed by fixed-point iteration so that
///     the whole-body COM of the robot's model is at (r, z_walk);
///   * two analytic leg IKs.
/// All poses are in the support frame {A} (support ankle projection at the origin, yaw 0).
#include "core/lipm.h"
#include "core/robot_spec.h"
#include "plants/gtx3/multibody_spec.h"
#include "core/seam.h"
#include "plants/gtx3/kinematics.h"

namespace gaitproof::gtx3 {

/// A 1-D quintic re-planned from the current state (p, v, a) to (target, 0, 0) in τ seconds.
struct Quintic {
  double c[6]{0, 0, 0, 0, 0, 0};
  double tau_s{0.0};
  double t_s{0.0};  ///< local time since the last re-plan
  void Plan(double p, double v, double a, double target, double tau);
  void Hold(double p);
  double Pos(double t) const;
  double Vel(double t) const;
  double Acc(double t) const;
};

class PatternGenerator {
 public:
  PatternGenerator(const Kinematics& kin, const Gtx3RobotSpec& spec);

  /// Starts in double support: support foot at the origin, the other foot flat at
  /// `swing_start_A` (yaw 0), COM reference (com_A, com_vel_A).
  void Reset(Side support, const Vec2& com_A, const Vec2& com_vel_A, const Vec2& swing_start_A);

  /// One control tick of `dt_s`: advances the references under `cmd` and returns the joint
  /// commands (servo order) for the reference `preview` seconds ahead.
  JointVector Tick(const StepCommand& cmd, double dt_s);
  /// The adaptation blend of the model state towards the estimate (docs/plants.md §2.7):
  /// r ← r + k_c·(ĉ − r), ṙ ← ṙ + k_v·(ĉ̇ − ṙ), with k_c, k_v from the spec (per tick).
  void Correct(const Vec2& com_est_A, const Vec2& com_vel_est_A);

  /// Heading hold (PatternGeneratorSpec::heading_gain): the estimated heading error of the
  /// support sole (rad, + = turned left of the commanded heading), for the next foothold yaw.
  void SetHeadingError(double e_rad) { heading_error_ = e_rad; }
  /// The commanded yaw of the current foothold relative to the support sole (the controller's,
  /// without the heading correction).
  double commanded_step_yaw_rad() const { return cmd_yaw_; }

  /// The support exchange: the swing foot becomes the support; references re-expressed.
  void Exchange();

  /// Joint angles realising the pelvis/COM and feet of the current (not previewed) reference.
  JointVector PostureNow();
  /// Torso pose in {A} found by the last COM IK for the current reference.
  const Iso3& torso_A() const { return torso_now_A_; }

  Side support() const { return support_; }
  double t_swing_s() const { return t_swing_s_; }
  /// Swing phase s ∈ [0, 1] (0 at lift-off, 1 at the planned touchdown).
  double swing_phase() const { return phase_; }
  bool touchdown_time_reached() const { return time_reached_; }
  const Vec2& com_ref_A() const { return r_; }
  const Vec2& com_ref_vel_A() const { return rd_; }
  Vec2 swing_ref_A() const { return Vec2(sx_.Pos(sx_.t_s), sy_.Pos(sy_.t_s)); }
  double swing_yaw_ref_rad() const { return syaw_.Pos(syaw_.t_s); }
  bool zmp_saturated() const { return zmp_saturated_; }
  bool ik_saturated() const { return ik_saturated_; }
  /// The clamped pivot of the last tick, in {A}.
  const Vec2& pivot_A() const { return pivot_A_; }
  /// The reference's acceleration ω²(r − Z) in {A}.
  Vec2 com_ref_acc_A() const { return omega_ * omega_ * (r_ - pivot_A_); }
  double omega_radps() const { return omega_; }

 private:
  JointVector Solve(const Vec2& com_A, const Vec2& swing_A, double swing_yaw, double swing_z, Iso3* torso_A);

  const Kinematics& kin_;
  PatternGeneratorSpec p_;
  ServoSpec servo_;
  FootSpec foot_;
  double omega_{0.0};
  double mass_kg_{0.0};
  double g_{0.0};
  Side support_{Side::kRight};
  Vec2 r_{0, 0}, rd_{0, 0};
  Quintic sx_, sy_, syaw_;
  Vec2 target_{0, 0};
  double target_yaw_{0.0};
  double z_{0.0};
  double t_swing_s_{0.0};
  double phase_{0.0};
  bool time_reached_{false};
  bool zmp_saturated_{false};
  bool ik_saturated_{false};
  Vec2 pivot_A_{0, 0};
  double heading_error_{0.0};
  double cmd_yaw_{0.0};
  Iso3 torso_now_A_{Iso3::Identity()};
  Iso3 torso_guess_A_{Iso3::Identity()};
};

/// LIPM closed form over h seconds about pivot z (per axis): (x, v) ← Φ(h)(x − z, v) + (z, 0).
/// Eq. S2 itself is lipm::Propagate (src/core/lipm.h), shared with the controller and the LIPM plant.
inline void LipmAdvance(double omega, double h, double z, double* x, double* v) {
  const lipm::AxisState s = lipm::Propagate({*x, *v}, z, omega, h);
  *x = s.x;
  *v = s.v;
}

}  // namespace gaitproof::gtx3
