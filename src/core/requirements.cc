#include "core/requirements.h"

#include <cctype>
#include <set>
#include <stdexcept>

namespace gaitproof {

namespace {

const std::vector<ParameterBlockFactory>& NoBlocks() {
  static const std::vector<ParameterBlockFactory> kNone;
  return kNone;
}

const std::vector<ParameterBlockFactory>& (*g_block_source)() = &NoBlocks;

}  // namespace

void SetParameterBlockSource(const std::vector<ParameterBlockFactory>& (*source)()) { g_block_source = source; }

MonitorParameters::MonitorParameters() {
  for (ParameterBlockFactory make : g_block_source()) blocks_.push_back(make());
}

MonitorParameters::MonitorParameters(const MonitorParameters& o) {
  for (const auto& b : o.blocks_) blocks_.push_back(b->Clone());
}

MonitorParameters& MonitorParameters::operator=(const MonitorParameters& o) {
  if (this != &o) {
    std::vector<std::unique_ptr<ParameterBlock>> copy;
    for (const auto& b : o.blocks_) copy.push_back(b->Clone());
    blocks_ = std::move(copy);
  }
  return *this;
}

void* MonitorParameters::Find(const std::type_info& type) {
  for (auto& b : blocks_)
    if (b->Type() == type) return b->Data();
  throw std::logic_error(std::string("monitor parameters ") + type.name() + " are not registered");
}

void NamedConstants::Load(const ConfigNode& n) {
  if (!n.IsMap()) n.Fail("expected a map of names to numbers");
  values.clear();
  for (const auto& kv : n.node()) {
    const std::string name = MapKey(n, kv.first);
    bool ok = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
    for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    const ConfigNode v = n.Child(name);
    if (!ok) v.Fail("expected a name of letters, digits and '_' (not starting with a digit)");
    values[name] = v.AsDouble();
  }
}

nlohmann::json NamedConstants::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : values) j[k] = v;
  return j;
}

void RequirementSet::Validate(const std::string& origin) const {
  if (requirements.empty()) throw InputError(origin + ": key 'requirements': expected at least one requirement");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < requirements.size(); ++i) {
    const auto& r = requirements[i];
    if (r.id.empty())
      throw InputError(origin + ": key 'requirements[" + std::to_string(i) + "].id': expected a non-empty id");
    if (!ids.insert(r.id).second)
      throw InputError(origin + ": key 'requirements[" + std::to_string(i) + "].id': duplicate id '" + r.id + "'");
  }
}

RequirementSet LoadRequirementSet(const std::string& file) {
  RequirementSet set = LoadYamlFile<RequirementSet>(file);
  set.Validate(file);
  return set;
}

}  // namespace gaitproof
