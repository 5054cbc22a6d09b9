#pragma once
/// The GTX-III's physics as the robot software above it sees it (plants/gtx3/gtx3_plant.cc):
/// one interface, one implementation per engine, so that the pattern generator, IK, estimator,
/// servo latency and IMU models, fault channels and Truth are the same lines of code on every
/// engine. Implementations:
///   * Multibody (plants/gtx3/multibody.h): the project's semi-implicit stepper, and Simbody's
///     error-controlled integrators (CPodes with the geared rotor is the reference);
///   * MujocoPhysics (plants/gtx3_mujoco/mujoco_physics.h): MuJoCo's dynamics and contact,
///     built from the same URDF and robot spec.
/// Inputs (servo targets, torque scale, push, model error, friction scale) are held constant
/// between calls and changed only through the setters. Joints are in servo order
/// (MultibodyNames right_leg_joints, then left_leg_joints), {W} is the ground frame, z up,
/// ground plane z = 0. Numerical failure is reported by StepTo's return value, never thrown.
#include <vector>

#include "core/plant.h"
#include "core/seam.h"
#include "plants/gtx3/kinematics.h"

namespace gaitproof::gtx3 {

/// One contact's ground force at the current state.
struct SphereContact {
  V3 point_W{V3::Zero()};   ///< contact point on the ground plane
  V3 force_W{V3::Zero()};   ///< force of the ground on the body
  int foot{-1};             ///< FootIndex of its foot, −1 for a non-foot body
};

/// IMU reading (ideal, before the sensor model): torso-frame angular velocity and specific force.
struct ImuIdeal {
  V3 gyro_radps{V3::Zero()};
  V3 specific_force_mps2{V3::Zero()};
};

class Physics {
 public:
  virtual ~Physics() = default;

  /// Sets the configuration and velocity (torso pose, twist in {W}), sets the servo targets to
  /// q, clears push and model error, and (re)starts the integration at time t_s.
  virtual void SetState(double t_s, const Iso3& X_WT, const V3& omega_W, const V3& v_W, const JointVector& q,
                        const JointVector& qdot) = 0;
  /// Integrates to the report time `report_s` without stepping past `hard_s` (the next input
  /// change). Returns kOk, kFailure (integrator error) or kNonFinite.
  virtual SolverStatus StepTo(double report_s, double hard_s) = 0;
  virtual double time_s() const = 0;

  virtual void SetServoTargets(const JointVector& q_cmd) = 0;
  /// Each servo's torque limit scaled (the servo.<joint> scale fault).
  virtual void SetServoTorqueScale(const JointVector& scale) = 0;
  /// Force on the torso COM, {W}.
  virtual void SetPushForce(const V3& force_W) = 0;
  /// Extra mass `dm_kg` at torso-frame point `at_T` and a shift `com_shift_T` of the torso COM,
  /// both as static gravity loads on the torso (their inertia is not modelled).
  virtual void SetModelError(double dm_kg, const V3& at_T, const V3& com_shift_T) = 0;
  virtual void SetFrictionScale(double scale) = 0;

  // Outputs at the current time.
  virtual JointVector q() const = 0;
  virtual JointVector qdot() const = 0;
  virtual Iso3 TorsoPose() const = 0;
  /// Pose of the RobotModel link `model_link` (Kinematics::model() order).
  virtual Iso3 LinkPose(int model_link) const = 0;
  virtual V3 Com() const = 0;
  virtual V3 ComVelocity() const = 0;
  virtual double TotalMass() const = 0;
  /// At the model frame MultibodyNames::imu_link.
  virtual ImuIdeal Imu() const = 0;
  /// Every loaded contact now (foot spheres carry their FootIndex).
  virtual void Contacts(std::vector<SphereContact>* out) const = 0;
  virtual PlantCounters counters() const = 0;
};

}  // namespace gaitproof::gtx3
