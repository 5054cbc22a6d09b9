#pragma once
/// The monitor registry, the one place that knows the monitor kinds. Each monitor file
/// registers its kind with one line at namespace gaitproof scope, naming the signal its margin
/// gives formula requirements (docs/requirements.md §5; "" for none) and that signal's unit:
///   GAITPROOF_REGISTER_MONITOR(FallMonitor, "fall", "fall_margin", "1");
/// (monitors/CMakeLists.txt generates the list that runs those registrations). The kind is
/// Requirement::monitor; the requirement supplies the id and the monitor's parameters, the robot
/// spec the foot, z0 and the step limits.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "stl/stl.h"

namespace gaitproof {

using MonitorFactory = std::unique_ptr<Monitor> (*)(const Requirement&, const RobotSpec&);

template <class M>
std::unique_ptr<Monitor> MakeMonitorOf(const Requirement& r, const RobotSpec& s) {
  return std::make_unique<M>(r, s);
}

class MonitorRegistry {
 public:
  void Add(const char* kind, MonitorFactory make, const char* signal, const char* unit) {
    entries_.push_back({kind, make, signal, unit});
  }
  struct Entry {
    std::string kind;
    MonitorFactory make;
    std::string signal;  ///< the margin's name as a formula signal ("" for none)
    std::string unit;
  };
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

/// Generated (monitors/CMakeLists.txt): runs every GAITPROOF_REGISTER_MONITOR line.
void RegisterMonitorKinds(MonitorRegistry& registry);

/// Defines the registration function of monitor class `Class` under `kind` (see above).
#define GAITPROOF_REGISTER_MONITOR(Class, kind, signal, unit)                        \
  void GaitproofRegisterMonitor_##Class(::gaitproof::MonitorRegistry& registry) {    \
    registry.Add(kind, &::gaitproof::MakeMonitorOf<Class>, signal, unit);            \
  }                                                                                  \
  static_assert(true, "")

/// A new monitor for `requirement`. Throws InputError naming the requirement id for an unknown
/// monitor kind, and for a formula (which needs MakeMonitors with the control period).
std::unique_ptr<Monitor> MakeMonitor(const Requirement& requirement, const RobotSpec& spec);

/// What MakeMonitors derives from a requirement set and the control period alone, once for
/// many episodes: every formula compiled, the signals they use, and which monitor of the set
/// provides a margin signal.
struct CompiledRequirementSet {
  std::vector<stl::Formula> formulas;  ///< one per requirement; empty (root −1) for a monitor kind
  std::vector<int> used;               ///< signals the formulas use, in order of first use
  std::vector<std::pair<int, std::size_t>> provided;  ///< (signal, index of the requirement giving it)
};

/// Compiles the formulas of `set` for `period_s`, the control period; 0 refuses a formula.
/// Throws InputError naming the requirement.
CompiledRequirementSet CompileRequirementSet(const RequirementSet& set, double period_s);

/// One monitor per requirement of `set`, in the set's order. A formula requirement
/// (monitors/stl_requirement.h) is compiled for `period_s`, the control period; 0 refuses one.
std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec,
                                                   double period_s = 0.0);
/// The same, with the formulas compiled beforehand (CompileRequirementSet of the same set).
std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec,
                                                   const CompiledRequirementSet& compiled);

/// The registered monitor kinds, in registration order.
std::vector<std::string> MonitorKinds();
/// The registry's entries (kind, factory, margin signal, unit), in registration order.
const std::vector<MonitorRegistry::Entry>& MonitorEntries();

/// Checks every `requirements[i].monitor` of the requirement set read from `set_node` names a
/// registered kind (or is a formula, `stl:`); throws InputError "<file>:<line>: key
/// 'requirements[i].monitor': expected one of: ...; got '...'" otherwise. (Requirement loading
/// in core takes any kind string.)
void CheckMonitorKinds(const ConfigNode& set_node);

}  // namespace gaitproof
