#pragma once
/// Robot-side kinematics of the GTX-III (docs/plants.md §2.6): forward kinematics and the
/// whole-body COM of the URDF model, and the analytic 6-DOF leg IK (hip yaw–roll–pitch axes
/// intersecting, knee, ankle pitch–roll intersecting). This is the robot's own model (its
/// belief), never Simbody's state.
///
/// Joint vectors are in *servo order*: [0..5] right leg, [6..11] left leg, each leg hip yaw,
/// hip roll, hip pitch, knee, ankle pitch, ankle roll (MultibodyNames). Angles in rad. Poses
/// are of the torso frame (the URDF root; its origin is the pelvis) and of the foot frames
/// (origin at the ankle-axis intersection), both in a common frame, usually {A} or {W}.
#include <array>
#include <vector>

#include "core/types.h"
#include "plants/gtx3/robot_model.h"

namespace gaitproof::gtx3 {

constexpr int kJointsPerLeg = 6;
constexpr int kNumServos = 2 * kJointsPerLeg;
using JointVector = Eigen::Matrix<double, kNumServos, 1>;

/// Servo index of leg joint `k` (0..5) of side `s`.
inline int ServoIndex(Side s, int k) { return (s == Side::kRight ? 0 : kJointsPerLeg) + k; }

class Kinematics {
 public:
  /// Extracts the leg chains named in `names` from `model` and checks the structure the
  /// analytic IK assumes (axes z, x, y, y, y, x; intersecting hip and ankle axes; no rotated
  /// joint frames). Throws InputError otherwise. `knee_min_rad` is the IK's straight-knee stop.
  Kinematics(const RobotModel& model, const MultibodyNames& names, double knee_min_rad);

  const RobotModel& model() const { return model_; }
  /// Model joint index of each servo.
  const std::array<int, kNumServos>& servo_joints() const { return servo_joints_; }
  int foot_link(Side s) const { return foot_link_[FootIndex(s)]; }
  int torso_link() const { return 0; }

  /// Poses of every model link (model order) for torso pose X_T and joints q.
  void LinkPoses(const Iso3& X_T, const JointVector& q, std::vector<Iso3>* poses) const;
  /// Whole-body COM for torso pose X_T and joints q.
  V3 Com(const Iso3& X_T, const JointVector& q) const;
  /// Pose of the foot frame of side s.
  Iso3 FootPose(Side s, const Iso3& X_T, const JointVector& q) const;

  /// Analytic leg IK: writes the six joints of side `s` into `q` so that the foot frame reaches
  /// X_F with the torso at X_T. Returns true when it had to saturate (reach or joint limits).
  bool LegIk(Side s, const Iso3& X_T, const Iso3& X_F, JointVector* q) const;

  /// Quasi-static joint torques (servo order; the torque each servo applies to its distal
  /// link) that hold the posture (X_T, q) with the whole ground reaction `grf_W` acting at
  /// `grf_point` on the foot of side `support`, and gravity `g` (−z) on every link. Per
  /// joint: τ = −axis·Σ over the distal subtree of (p − p_joint) × F.
  JointVector StaticTorques(const Iso3& X_T, const JointVector& q, Side support, const V3& grf_point,
                            const V3& grf_W, double g) const;

  double thigh_m() const { return thigh_m_; }
  double shank_m() const { return shank_m_; }
  /// Height of the ankle-axis intersection above the sole (from the foot contact spheres).
  double ankle_height_m() const { return ankle_height_m_; }
  /// Sole corners in the foot frame, from the foot contact spheres' lowest points.
  const std::vector<V3>& sole_points_F() const { return sole_points_F_; }

 private:
  RobotModel model_;
  std::array<int, kNumServos> servo_joints_{};
  std::array<int, 2> foot_link_{};
  std::array<V3, 2> hip_point_T_{};  ///< hip roll/pitch intersection in the torso frame
  double thigh_m_{0.0};
  double shank_m_{0.0};
  double knee_min_rad_{0.0};
  double ankle_height_m_{0.0};
  std::vector<V3> sole_points_F_;
};

/// Rotation about x, y or z by `a` rad.
Mat3 RotX(double a);
Mat3 RotY(double a);
Mat3 RotZ(double a);

}  // namespace gaitproof::gtx3
