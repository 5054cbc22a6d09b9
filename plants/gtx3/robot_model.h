#pragma once
/// The robot's kinematic and inertial model read from its URDF with urdfdom. One model serves
/// the Simbody plant (the robot as built) and the robot-side software (its belief: FK, COM, IK).
/// Frames: each link's frame is its joint frame (URDF convention); lengths in m, masses in kg,
/// inertias in kg·m² about the link COM in the link frame. Fixed joints are merged into the
/// parent link (mass lumped, frames and collision spheres re-expressed on the parent).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "plants/gtx3/multibody_spec.h"

namespace gaitproof::gtx3 {

using Mat3 = Eigen::Matrix3d;
using Iso3 = Eigen::Isometry3d;
using V3 = Eigen::Vector3d;

/// A contact sphere fixed on a link.
struct ContactSphere {
  V3 centre_L{V3::Zero()};  ///< in the link frame
  double radius_m{0.0};
};

struct ModelLink {
  std::string name;
  int parent{-1};                      ///< parent link index, −1 for the root (free base)
  Iso3 X_PJ{Iso3::Identity()};         ///< this link's frame at q = 0, in the parent's frame
  V3 axis_L{V3::UnitZ()};              ///< revolute axis in this link's frame (unit)
  int joint{-1};                       ///< index into RobotModel::joints, −1 for the root
  double mass_kg{0.0};
  V3 com_L{V3::Zero()};
  Mat3 inertia_com_L{Mat3::Zero()};
  std::vector<ContactSphere> spheres;
};

struct ModelJoint {
  std::string name;
  int link{-1};                        ///< the child link it moves
  double lower_rad{0.0};
  double upper_rad{0.0};
  double effort_Nm{0.0};
};

/// A named frame on a link (merged fixed links such as the IMU).
struct ModelFrame {
  std::string name;
  int link{-1};
  Iso3 X_LF{Iso3::Identity()};
};

struct RobotModel {
  std::vector<ModelLink> links;        ///< parents before children; links[0] is the root
  std::vector<ModelJoint> joints;
  std::vector<ModelFrame> frames;

  int LinkIndex(const std::string& name) const;   ///< throws InputError if absent
  int JointIndex(const std::string& name) const;  ///< throws InputError if absent
  const ModelFrame& Frame(const std::string& name) const;  ///< links and merged frames
  double TotalMass() const;
};

/// Parses `urdf_path` (urdf::parseURDFFile) into a RobotModel. Throws InputError naming the
/// file on a parse failure, a joint type other than revolute/continuous/fixed, or a link with
/// moving children and no mass.
RobotModel LoadRobotModel(const std::string& urdf_path);

}  // namespace gaitproof::gtx3
