#pragma once
/// The monitor registry, the one place that knows the monitor kinds. Each monitor file
/// registers its kind with one line at namespace gaitproof scope, naming the signal its margin
/// gives formula requirements (docs/requirements.md §5; "" for none) and that signal's unit:
///   GAITPROOF_REGISTER_MONITOR(FallMonitor, "fall", "fall_margin", "1");
/// (monitors/CMakeLists.txt generates the list that runs those registrations). The kind is
/// Requirement::monitor; the requirement supplies the id and the monitor's parameters, the robot
/// spec the foot, z0 and the step limits.
///
/// A monitor with parameters declares their struct in its own header (a Visit of its keys,
/// with their ranges and defaults, e.g. FallParameters in monitors/fall.h) and names it in its
/// class as `using Parameters = std::tuple<...>;`; the registration line then registers it, and
/// every requirement reads, range-checks and writes those keys (Requirement::params).
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "stl/stl.h"

namespace gaitproof {

using MonitorFactory = std::unique_ptr<Monitor> (*)(const Requirement&, const RobotSpec&);

/// The parameter structs a monitor class reads: its `Parameters` tuple, or none.
template <class M, class = void>
struct MonitorParametersOf {
  using type = std::tuple<>;
};
template <class M>
struct MonitorParametersOf<M, std::void_t<typename M::Parameters>> {
  using type = typename M::Parameters;
};

template <class M>
std::unique_ptr<Monitor> MakeMonitorOf(const Requirement& r, const RobotSpec& s) {
  return std::make_unique<M>(r, s);
}

class MonitorRegistry {
 public:
  void Add(const char* kind, MonitorFactory make, const char* signal, const char* unit) {
    entries_.push_back({kind, make, signal, unit});
  }
  /// Registers the parameter structs of monitor class M (each once, in order of first
  /// registration: every requirement reads and writes their keys in that order).
  template <class M>
  void AddParametersOf() {
    AddParameters(static_cast<typename MonitorParametersOf<M>::type*>(nullptr));
  }
  struct Entry {
    std::string kind;
    MonitorFactory make;
    std::string signal;  ///< the margin's name as a formula signal ("" for none)
    std::string unit;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  const std::vector<ParameterBlockFactory>& parameter_blocks() const { return blocks_; }

 private:
  template <class... P>
  void AddParameters(std::tuple<P...>*) {
    (AddParameter(typeid(P), [] { return std::unique_ptr<ParameterBlock>(std::make_unique<ParameterBlockOf<P>>()); }), ...);
  }
  void AddParameter(const std::type_info& type, ParameterBlockFactory make) {
    for (const std::type_info* t : block_types_)
      if (*t == type) return;
    block_types_.push_back(&type);
    blocks_.push_back(make);
  }
  std::vector<Entry> entries_;
  std::vector<ParameterBlockFactory> blocks_;
  std::vector<const std::type_info*> block_types_;
};

/// Generated (monitors/CMakeLists.txt): runs every GAITPROOF_REGISTER_MONITOR line.
void RegisterMonitorKinds(MonitorRegistry& registry);

/// Defines the registration function of monitor class `Class` under `kind` (see above).
#define GAITPROOF_REGISTER_MONITOR(Class, kind, signal, unit)                        \
  void GaitproofRegisterMonitor_##Class(::gaitproof::MonitorRegistry& registry) {    \
    registry.Add(kind, &::gaitproof::MakeMonitorOf<Class>, signal, unit);            \
    registry.AddParametersOf<Class>();                                               \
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
