#include "monitors/registry.h"

#include "core/error.h"
#include "monitors/stl_requirement.h"

namespace gaitproof {
namespace {

const MonitorRegistry& Registry() {
  static const MonitorRegistry registry = [] {
    MonitorRegistry r;
    RegisterMonitorKinds(r);
    return r;
  }();
  return registry;
}

std::string KindList() {
  std::string known;
  for (const auto& e : Registry().entries()) known += (known.empty() ? "" : ", ") + e.kind;
  return known;
}

}  // namespace

std::unique_ptr<Monitor> MakeMonitor(const Requirement& requirement, const RobotSpec& spec) {
  if (!requirement.stl.empty())
    throw InputError("requirement '" + requirement.id + "': a formula requirement needs the control period");
  for (const auto& e : Registry().entries())
    if (requirement.monitor == e.kind) return e.make(requirement, spec);
  throw InputError("requirement '" + requirement.id + "': key 'monitor': unknown monitor kind '" +
                   requirement.monitor + "', expected one of: " + KindList());
}

std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec,
                                                   double period_s) {
  std::vector<std::unique_ptr<Monitor>> monitors;
  monitors.reserve(set.requirements.size());
  for (const Requirement& r : set.requirements) {
    if (!r.stl.empty()) {
      if (!(period_s > 0.0)) throw InputError("requirement '" + r.id + "': a formula requirement needs the control period");
      monitors.push_back(std::make_unique<StlRequirementMonitor>(r, set.constants.values, spec, period_s));
    } else {
      monitors.push_back(MakeMonitor(r, spec));
    }
  }
  return monitors;
}

const std::vector<MonitorRegistry::Entry>& MonitorEntries() { return Registry().entries(); }

std::vector<std::string> MonitorKinds() {
  std::vector<std::string> kinds;
  for (const auto& e : Registry().entries()) kinds.push_back(e.kind);
  return kinds;
}

void CheckMonitorKinds(const ConfigNode& set_node) {
  const ConfigNode list = set_node.Child("requirements");
  if (!list.IsSequence()) return;
  for (std::size_t i = 0; i < list.node().size(); ++i) {
    if (!list.Element(i).IsMap() || !list.Element(i).node()["monitor"]) continue;  // a formula: `stl:`
    const ConfigNode kind = list.Element(i).Child("monitor");
    if (!kind.IsScalar()) continue;
    const std::string v = kind.AsString();
    if (v == "stl" && list.Element(i).node()["stl"]) continue;  // a formula (resolved form)
    bool known = false;
    for (const auto& e : Registry().entries()) known = known || e.kind == v;
    if (!known) kind.Fail("expected one of: " + KindList() + "; got '" + v + "'");
  }
}

}  // namespace gaitproof
