#pragma once
/// The GTX-III plant (registry name "gtx3"): the robot as built, in Simbody, with its own
/// robot-side software, behind the one Plant interface. The software talks to its physics
/// through gtx3::Physics only (plants/gtx3/physics.h), so other engines run the same lines
/// (MakeGtx3PlantOn; plant gtx3_mujoco, plants/gtx3_mujoco). Per control tick, in order: pattern
/// generator → whole-body-COM leg IK → servo commands (bus latency) → Simbody with compliant
/// contact → IMU and encoders → estimator (IMU + encoders only) → Feedback. Truth is measured
/// from the Simbody state and the contact forces (plants/gtx3/README.md).
#include <array>
#include <functional>
#include <memory>
#include <string>

#include "core/plant.h"
#include "core/robot_spec.h"
#include "plants/gtx3/multibody_spec.h"

namespace gaitproof {

/// Creates the plant for `spec` (spec.multibody holds its parameters; spec.multibody.urdf is
/// relative to `repo_root`). Throws InputError for an unreadable or unsuitable URDF.
std::unique_ptr<Plant> MakeGtx3Plant(const Gtx3RobotSpec& spec, const std::string& repo_root);

namespace gtx3 {
class Kinematics;
class Physics;
}  // namespace gtx3

/// Makes the engine below the robot software (plants/gtx3/physics.h) for the robot's
/// kinematics, its spec and the URDF's resolved path.
using Gtx3PhysicsFactory = std::function<std::unique_ptr<gtx3::Physics>(
    const gtx3::Kinematics& kin, const Gtx3RobotSpec& spec, const std::string& urdf_path)>;

/// The same robot software over another engine: the plant reports `name` (its registry
/// name). MakeGtx3Plant is this with name "gtx3" and the Multibody engine (multibody.h).
std::unique_ptr<Plant> MakeGtx3PlantOn(const Gtx3RobotSpec& spec, const std::string& repo_root,
                                       const std::string& name, const Gtx3PhysicsFactory& physics);

/// The robot-side software's internal state after the last tick, for diagnostics and the
/// exploratory trace tool (plants/gtx3/tools). All planar quantities are in the plant's
/// current support frame {A}.
struct Gtx3Internals {
  Side pg_support{Side::kRight};
  Vec2 com_ref_A{0.0, 0.0};       ///< pattern generator's COM reference
  Vec2 com_ref_vel_A{0.0, 0.0};
  Vec2 pivot_A{0.0, 0.0};         ///< pivot after clamping to the sole
  Vec2 swing_ref_A{0.0, 0.0};     ///< swing ankle reference (horizontal)
  double swing_phase{0.0};
  bool ik_saturated{false};
  Vec2 est_com_A{0.0, 0.0};       ///< estimator state before the latency preview
  Vec2 est_com_vel_A{0.0, 0.0};
  double est_tilt_rad{0.0};
  double est_swing_height_m{0.0};
  Vec2 est_swing_A{0.0, 0.0};     ///< swing ankle in {A} from the encoders (estimator)
  bool fall_hold{false};
  Vec2 torso_roll_pitch{0.0, 0.0};  ///< true torso roll and pitch (rad, ZYX Euler), diagnostics only
  std::array<Vec2, 2> foot_roll_pitch{};  ///< true roll and pitch of each sole ([0] right)
  std::array<double, 2> foot_yaw_W{};     ///< true yaw of each sole in {W} ([0] right, ZYX Euler)
  std::array<Vec3, 2> sole_centre_W{};    ///< true mean of each sole's corner contact points in {W} ([0] right)
  double heading_est_rad{0.0};        ///< estimated yaw of the support sole in {W} (continuous)
  double heading_drift_radps{0.0};    ///< the estimator's measured yaw drift rate of its attitude filter
  bool heading_ready{false};          ///< enough loaded single-support time to trust that rate
  double heading_commanded_rad{0.0};  ///< the commanded step yaws summed: the heading to hold
  // The servo inputs and the true multibody state, for replaying a run in another simulator
  // (tests/bench/bench_gtx3.cc). Joints in servo order: MultibodyNames right_leg_joints, then
  // left_leg_joints. World frame {W} (the Simbody ground, z up).
  std::array<double, 12> servo_command{};  ///< joint command issued this tick (reaches the servos after the latency)
  std::array<double, 12> servo_target{};   ///< targets the servos hold now
  Vec3 push_W{0.0, 0.0, 0.0};              ///< push force on the torso COM now
  std::array<double, 12> joint_q{};        ///< true joint angles [rad]
  std::array<double, 12> joint_qdot{};     ///< true joint rates [rad/s]
  Vec3 torso_position_W{0.0, 0.0, 0.0};    ///< torso (URDF root link) frame origin
  Eigen::Matrix3d torso_rotation_W{Eigen::Matrix3d::Identity()};  ///< torso frame orientation
};

/// Copies the internals of `plant` if it is a gtx3 plant; false otherwise.
bool ReadGtx3Internals(const Plant& plant, Gtx3Internals* out);

}  // namespace gaitproof
