#include "core/plant_registry.h"

namespace gaitproof {

const PlantOptions& PlantOptionSet::Section(const std::string& key) const {
  for (const auto& [k, o] : sections_)
    if (k == key) return o;
  GP_CHECK(false, "no plant option section '" << key << "'");
  return sections_.front().second;
}

PlantOptions& PlantOptionSet::Section(const std::string& key) {
  for (auto& [k, o] : sections_)
    if (k == key) return o;
  GP_CHECK(false, "no plant option section '" << key << "'");
  return sections_.front().second;
}

void PlantOptionSet::Validate(const std::string& origin) const {
  for (const auto& [key, options] : sections_) options.Validate(origin);
}

void PlantRegistry::Add(PlantRegistration r) {
  for (auto& e : entries_)
    if (e.name == r.name) {
      e = std::move(r);
      return;
    }
  entries_.push_back(std::move(r));
}

const PlantRegistration* PlantRegistry::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

void CheckPlantSections(const PlantRegistry& registry, const std::vector<PlantSectionNames>& table) {
  for (const PlantSectionNames& row : table) {
    const PlantRegistration* r = registry.Find(row.name);
    GP_CHECK(r, "plant '" << row.name << "' is declared by its CMake call but not registered");
    GP_CHECK(r->options_key == row.options_key && r->robot_section == row.robot_section,
             "plant '" << row.name << "': its registration names the sections ('" << r->options_key << "', '"
                       << r->robot_section << "'), its CMake call ('" << row.options_key << "', '"
                       << row.robot_section << "')");
  }
}

PlantRegistry& Plants() {
  static PlantRegistry registry;
  return registry;
}

}  // namespace gaitproof
