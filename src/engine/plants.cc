#include "engine/plants.h"

#include <utility>

#include "engine/campaign.h"
#include "plants/lipm/lipm_plant.h"
#ifdef GAITPROOF_HAVE_GTX3
#include "plants/gtx3/gtx3_plant.h"
#endif

namespace gaitproof {

namespace {

struct Registry {
  std::vector<std::pair<std::string, PlantFactory>> plants;
  Registry() {
    plants.emplace_back("lipm", [](const Campaign& c) { return MakeLipmPlant(c.robot.spec, c.lipm); });
#ifdef GAITPROOF_HAVE_GTX3
    plants.emplace_back("gtx3", [](const Campaign& c) { return MakeGtx3Plant(c.robot.spec, RepositoryRoot()); });
#endif
  }
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

}  // namespace

std::string RepositoryRoot() { return GAITPROOF_SOURCE_DIR; }

void RegisterPlant(const std::string& name, PlantFactory factory) {
  for (auto& [n, f] : TheRegistry().plants)
    if (n == name) {
      f = std::move(factory);
      return;
    }
  TheRegistry().plants.emplace_back(name, std::move(factory));
}

std::vector<std::string> PlantNames() {
  std::vector<std::string> names;
  for (const auto& p : TheRegistry().plants) names.push_back(p.first);
#ifndef GAITPROOF_HAVE_GTX3
  names.push_back("gtx3");  // a valid name; MakePlant says this build does not have it
#endif
  return names;
}

std::unique_ptr<Plant> MakePlant(const Campaign& c) {
  for (const auto& [name, factory] : TheRegistry().plants)
    if (name == c.plant) return factory(c);
  throw InputError("plant '" + c.plant + "' is not available in this build");
}

std::vector<std::string> PlantChannels(const Campaign& c) { return MakePlant(c)->FaultChannels(); }

}  // namespace gaitproof
