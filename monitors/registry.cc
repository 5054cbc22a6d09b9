#include "monitors/registry.h"

#include <algorithm>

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
  std::vector<std::unique_ptr<Monitor>> monitors(set.requirements.size());
  std::vector<int> used;
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (r.stl.empty()) {
      monitors[i] = MakeMonitor(r, spec);
      continue;
    }
    if (!(period_s > 0.0)) throw InputError("requirement '" + r.id + "': a formula requirement needs the control period");
    for (int s : CompileRequirementFormula(r, set.constants.values, period_s).signals_used)
      if (std::find(used.begin(), used.end(), s) == used.end()) used.push_back(s);
  }
  if (used.empty()) return monitors;
  // A monitor of the set with its kind's default parameters already computes that kind's margin
  // signal: the formulas read it instead of computing it again.
  std::vector<std::pair<int, const Monitor*>> provided;
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (!r.stl.empty()) continue;
    const int s = MarginSignalIndex(r.monitor);
    if (s < 0 || std::find(used.begin(), used.end(), s) == used.end()) continue;
    bool taken = false;
    for (const auto& p : provided) taken = taken || p.first == s;
    Requirement defaults;
    defaults.id = r.id;
    defaults.monitor = r.monitor;
    defaults.max_failure_probability = r.max_failure_probability;
    defaults.description = r.description;
    if (!taken && ToJson(defaults) == ToJson(r)) provided.emplace_back(s, monitors[i].get());
  }
  auto hub = std::make_shared<StlSignalHub>(spec, used, provided);
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (!r.stl.empty())
      monitors[i] = std::make_unique<StlRequirementMonitor>(r, set.constants.values, spec, period_s, hub);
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
