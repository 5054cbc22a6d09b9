#include "core/requirements.h"

#include <set>

namespace gaitproof {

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
