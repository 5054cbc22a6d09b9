#pragma once
/// The GTX-III plant (registry name "gtx3"): the robot as built, in Simbody, with its own
/// robot-side software, behind the one Plant interface. Per control tick, in order: pattern
/// generator → whole-body-COM leg IK → servo commands (bus latency) → Simbody with compliant
/// contact → IMU and encoders → estimator (IMU + encoders only) → Feedback. Truth is measured
/// from the Simbody state and the contact forces (plants/gtx3/README.md).
#include <memory>
#include <string>

#include "core/plant.h"
#include "core/robot_spec.h"

namespace gaitproof {

/// Creates the plant for `spec` (spec.multibody holds its parameters; spec.multibody.urdf is
/// relative to `repo_root`). Throws InputError for an unreadable or unsuitable URDF.
std::unique_ptr<Plant> MakeGtx3Plant(const RobotSpec& spec, const std::string& repo_root);

}  // namespace gaitproof
