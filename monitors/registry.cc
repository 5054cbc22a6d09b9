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

const std::vector<ParameterBlockFactory>& RegisteredParameterBlocks() { return Registry().parameter_blocks(); }

// Requirements read the registered parameter structs wherever this registry is linked (every
// program that makes monitors: the engine calls MakeMonitors).
[[maybe_unused]] const bool kParameterSourceSet = (SetParameterBlockSource(&RegisteredParameterBlocks), true);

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

CompiledRequirementSet CompileRequirementSet(const RequirementSet& set, double period_s) {
  CompiledRequirementSet out;
  out.formulas.resize(set.requirements.size());
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (r.stl.empty()) continue;
    if (!(period_s > 0.0)) throw InputError("requirement '" + r.id + "': a formula requirement needs the control period");
    out.formulas[i] = CompileRequirementFormula(r, set.constants.values, period_s);
    for (int s : out.formulas[i].signals_used)
      if (std::find(out.used.begin(), out.used.end(), s) == out.used.end()) out.used.push_back(s);
  }
  if (out.used.empty()) return out;
  // A monitor of the set with its kind's default parameters, but for any safety margin, already
  // computes that kind's margin signal (its LastUnshiftedMargin()): the formulas read it instead
  // of computing it again.
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (!r.stl.empty()) continue;
    const int s = MarginSignalIndex(r.monitor);
    if (s < 0 || std::find(out.used.begin(), out.used.end(), s) == out.used.end()) continue;
    bool taken = false;
    for (const auto& p : out.provided) taken = taken || p.first == s;
    Requirement defaults;
    defaults.id = r.id;
    defaults.monitor = r.monitor;
    defaults.max_failure_probability = r.max_failure_probability;
    defaults.description = r.description;
    defaults.safety_margin_m = r.safety_margin_m;
    if (!taken && ToJson(defaults) == ToJson(r)) out.provided.emplace_back(s, i);
  }
  return out;
}

std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec,
                                                   double period_s) {
  return MakeMonitors(set, spec, CompileRequirementSet(set, period_s));
}

std::vector<std::unique_ptr<Monitor>> MakeMonitors(const RequirementSet& set, const RobotSpec& spec,
                                                   const CompiledRequirementSet& compiled) {
  GP_CHECK(compiled.formulas.size() == set.requirements.size(), "MakeMonitors: compiled for another set");
  std::vector<std::unique_ptr<Monitor>> monitors(set.requirements.size());
  for (std::size_t i = 0; i < set.requirements.size(); ++i)
    if (set.requirements[i].stl.empty()) monitors[i] = MakeMonitor(set.requirements[i], spec);
  if (compiled.used.empty()) return monitors;
  std::vector<std::pair<int, const Monitor*>> provided;
  for (const auto& [s, i] : compiled.provided) provided.emplace_back(s, monitors[i].get());
  auto hub = std::make_shared<StlSignalHub>(spec, compiled.used, provided);
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (!r.stl.empty()) monitors[i] = std::make_unique<StlRequirementMonitor>(r, compiled.formulas[i], hub);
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
