#pragma once
/// The monitor registry: one registration line per monitor kind (registry.cc). The kind is
/// Requirement::monitor; the requirement supplies the id and the monitor's parameters, the robot
/// spec the foot, z0 and the step limits.
#include <memory>
#include <string>
#include <vector>

#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"

namespace gaitproof {

/// A new monitor for `requirement`. Throws InputError naming the requirement id for an unknown
/// monitor kind.
std::unique_ptr<Monitor> MakeMonitor(const Requirement& requirement, const RobotSpec& spec);

/// One monitor per requirement of `set`, in the set's order.
std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec);

/// The registered monitor kinds, in registration order.
std::vector<std::string> MonitorKinds();

}  // namespace gaitproof
