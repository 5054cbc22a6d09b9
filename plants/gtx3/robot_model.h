#pragma once
/// The robot's kinematic and inertial model read from its URDF with urdfdom. One model serves
/// the Simbody plant (the robot as built) and the robot-side software (its belief: FK, COM, IK).
/// Frames: each link's frame is its joint frame (URDF convention); lengths in m, masses in kg,
/// inertias in kg·m² about the link COM in the link frame. Fixed joints are merged into the
/// parent link (mass lumped, frames and collision spheres re-expressed on the parent).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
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

/// Limits of the URDF loader (docs/plants.md §2.2): what a URDF larger, deeper or less physical
/// than these is refused for, before any of it reaches the model.
constexpr std::uint64_t kMaxUrdfBytes = 8u << 20;   ///< file size
constexpr int kMaxUrdfDepth = 64;                   ///< XML element nesting
constexpr std::size_t kMaxUrdfLinks = 1000;         ///< links
constexpr double kMaxUrdfLength_m = 100.0;          ///< |origin component|, sphere radius
constexpr double kMaxUrdfLinkMass_kg = 1000.0;      ///< one link's mass
constexpr double kMaxUrdfInertia_kgm2 = 1000.0;     ///< |inertia entry|

/// Parses `urdf_path` (urdfdom) into a RobotModel. Throws InputError naming the file on: a path
/// that is not a regular file, a file over the limits above, any error the URDF library reports
/// (it would otherwise go on with a changed model), a joint type other than
/// revolute/continuous/fixed, joints that close a loop, a non-finite or out-of-range origin,
/// mass or inertia, an inertia that is not positive definite or breaks the triangle inequality,
/// a collision without geometry or a sphere radius that is not positive, a revolute joint
/// without ordered finite limits, a non-positive effort, or a moving link with no mass.
RobotModel LoadRobotModel(const std::string& urdf_path);

}  // namespace gaitproof::gtx3
