#include "engine/plants.h"

#include <utility>

#include "engine/campaign.h"
#include "plants/registry.h"

namespace gaitproof {

namespace {

/// Plants registered by tests (made from the whole campaign), after the built-in ones.
std::vector<std::pair<std::string, PlantFactory>>& CampaignPlants() {
  static std::vector<std::pair<std::string, PlantFactory>> plants;
  return plants;
}

}  // namespace

std::string RepositoryRoot() { return GAITPROOF_SOURCE_DIR; }

void RegisterPlant(const std::string& name, PlantFactory factory) {
  for (auto& [n, f] : CampaignPlants())
    if (n == name) {
      f = std::move(factory);
      return;
    }
  CampaignPlants().emplace_back(name, std::move(factory));
}

std::vector<std::string> PlantNames() {
  std::vector<std::string> names;
  for (const auto& p : BuiltinPlants().entries()) names.push_back(p.name);
  for (const auto& p : CampaignPlants())
    if (!BuiltinPlants().Find(p.first)) names.push_back(p.first);
  return names;
}

std::unique_ptr<Plant> MakePlant(const Campaign& c) {
  for (const auto& [name, factory] : CampaignPlants())
    if (name == c.plant) return factory(c);
  const PlantRegistration* r = BuiltinPlants().Find(c.plant);
  if (r == nullptr || !r->make) throw InputError("plant '" + c.plant + "' is not available in this build");
  return r->make(PlantSetup{c.robot.spec, c.plant_options, RepositoryRoot()});
}

std::vector<std::string> PlantChannels(const Campaign& c) { return MakePlant(c)->FaultChannels(); }

PlantOptionSet DefaultPlantOptions() {
  PlantOptionSet set;
  for (const auto& p : BuiltinPlants().entries())
    if (!p.options_key.empty()) set.Add(p.options_key, p.default_options());
  return set;
}

nlohmann::json ResolveRobotSpec(const RobotSpec& spec, const std::string& origin) {
  std::string known;
  for (const auto& [key, node] : spec.plant_sections.sections) {
    bool owned = false;
    for (const auto& p : BuiltinPlants().entries()) owned = owned || p.robot_section == key;
    if (!owned) {
      for (const auto& p : BuiltinPlants().entries())
        if (!p.robot_section.empty() && (", " + known + ", ").find(", " + p.robot_section + ", ") == std::string::npos)
          known += (known.empty() ? "" : ", ") + p.robot_section;  // once, when two plants read one section
      node.Fail("unknown key '" + key + "' (not a robot spec key, nor the section of a plant of this build: " +
                (known.empty() ? std::string("none has one") : known) + ")");
    }
  }
  nlohmann::json j = ToJson(spec);
  for (const auto& p : BuiltinPlants().entries())
    if (!p.robot_section.empty())
      j[p.robot_section] = p.resolve_robot_section(spec.plant_sections.Get(p.robot_section), origin);
  return j;
}

}  // namespace gaitproof
