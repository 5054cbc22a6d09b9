#pragma once
/// The GTX-III as built: a Simbody system made from the RobotModel (free-floating torso, one
/// pin per revolute joint, fixed links merged), with
///   * one position servo per joint (ServoSpec; reflected rotor inertia per armature_model),
///   * compliant sphere/half-space contact on every model sphere (ContactSpec), ground z = 0,
///   * an external push on the torso COM and a model-error load (mass, COM offset),
///   * gravity −z.
/// Inputs (servo targets, push, model error, friction scale) are held constant between calls
/// and changed only through the setters, each of which restarts the integrator
/// (Integrator::reinitialize), the way a sampled controller must (docs/plants.md §2.8).
/// Numerical failure is reported by StepTo's return value, never thrown.
///
/// Integration (MultibodySpec::integrator.method):
///   * semi_implicit (the spec's choice): fixed steps of semi-implicit Euler over the tree's
///     rigid-body dynamics, computed by the stepper itself (tree_dynamics.h: its own state,
///     kinematics, recursive Newton-Euler for f - c, composite-body mass matrix; no Simbody
///     call and no heap allocation per step; Simbody is the oracle it is tested against), with
///     the joint-space armature J_a on the mass matrix diagonal and the step linearly implicit
///     in each servo's own stiffness and damping and in each contact sphere's force law (normal
///     stiffness, Hunt-Crossley damping, regularised friction) through the contact-point
///     Jacobian:
///       (M + J_a + h·D + h²·K + Σ Jcᵀ(h·Bc + h²·Kc·e_zᵀ)Jc) u̇ = f − c − h·K·u − h·Σ Jcᵀ Kc (Jc u)_z.
///     The stiff poles (servo damping on light links, friction below the transition velocity)
///     then no longer set the step: 1 ms steps, about 110x real time on one core for the whole
///     closed-loop tick (bench_gtx3).
///     A restart costs nothing (no multistep history), which suits the 8 ms sampled loop.
///   * cpodes, rkm, rk3, see2: Simbody's error-controlled integrators; cpodes with the
///     geared_rotor armature is the reference the semi-implicit stepper is tested against
///     (tests/plants/gtx3/integrator_test.cc), at about 0.4x real time.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plants/gtx3/multibody_spec.h"
#include "core/plant.h"
#include "core/seam.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/physics.h"

namespace gaitproof::gtx3 {

/// The semi-implicit stepper's own dynamics against Simbody's at the same state (a test
/// oracle): largest absolute differences.
struct DynamicsMismatch {
  double generalized_force{0.0};        ///< f − c(q, u), all loads applied (N, N·m)
  double generalized_force_scale{0.0};  ///< largest |f − c| entry, for a relative measure
  double qdot{0.0};                     ///< N(q)·u
  double pose{0.0};                     ///< every body's origin (m) and rotation matrix entries
  double velocity{0.0};                 ///< every body's angular and origin velocity
  double com{0.0};                      ///< whole-body COM (m)
  double com_velocity{0.0};             ///< whole-body COM velocity (m/s)
};

class Multibody final : public Physics {
 public:
  Multibody(const Kinematics& kin, const MultibodySpec& spec, double gravity_mps2);
  ~Multibody() override;
  Multibody(const Multibody&) = delete;
  Multibody& operator=(const Multibody&) = delete;

  /// Sets the configuration and velocity (torso pose, twist in {W}; joints in servo order),
  /// sets the servo targets to q, clears push and model error, and (re)starts the integrator
  /// at time t_s.
  void SetState(double t_s, const Iso3& X_WT, const V3& omega_W, const V3& v_W, const JointVector& q,
                const JointVector& qdot) override;

  /// Integrates to the report time `report_s` without stepping past `hard_s` (the next input
  /// change): between them the state is interpolated (read-only); at `hard_s` it is exact.
  /// Returns kOk, kFailure (integrator error) or kNonFinite.
  SolverStatus StepTo(double report_s, double hard_s) override;
  SolverStatus StepTo(double t_s) { return StepTo(t_s, t_s); }
  double time_s() const override;

  void SetServoTargets(const JointVector& q_cmd) override;
  void SetServoTorqueScale(const JointVector& scale) override;
  void SetPushForce(const V3& force_W) override;
  /// Extra mass `dm_kg` at torso-frame point `at_T` and a shift `com_shift_T` of the torso COM,
  /// both as static gravity loads on the torso (their inertia is not modelled).
  void SetModelError(double dm_kg, const V3& at_T, const V3& com_shift_T) override;
  void SetFrictionScale(double scale) override;

  // Outputs at the current time.
  JointVector q() const override;
  JointVector qdot() const override;
  Iso3 TorsoPose() const override;
  Iso3 LinkPose(int model_link) const override;
  V3 Com() const override;
  V3 ComVelocity() const override;
  double TotalMass() const override;
  ImuIdeal Imu() const override;   ///< at the model frame MultibodyNames::imu_link
  void Contacts(std::vector<SphereContact>* out) const override;
  PlantCounters counters() const override { return counters_; }
  /// integrator.method semi_implicit only (a test oracle): the largest entry of the difference
  /// between the stepper's own mass matrix and Simbody's (calcM), and between its contact-point
  /// Jacobians and Simbody's (calcStationJacobian, at every contact sphere's centre), now.
  std::pair<double, double> JointSpaceModelMismatch() const;
  /// integrator.method semi_implicit only (a test oracle): the stepper's own kinematics and
  /// generalized forces (every input as set) against Simbody's, now.
  DynamicsMismatch OwnDynamicsMismatch() const;
  /// Message of the last integrator failure (empty if none).
  const std::string& last_error() const { return last_error_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlantCounters counters_;
  std::string last_error_;
};

}  // namespace gaitproof::gtx3
