#pragma once
/// The engine's view of the plant registry (src/core/plant_registry.h, filled by plants/):
/// the engine knows plants only through it. Tests may add purpose-built plants here.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/plant.h"
#include "core/plant_registry.h"

namespace gaitproof {

struct Campaign;

using PlantFactory = std::function<std::unique_ptr<Plant>(const Campaign&)>;

/// Registers a plant under `name` (the campaign's `plant:` key), made from the whole campaign;
/// for tests' purpose-built plants (the built-in plants register in plants/). Not thread-safe:
/// register before running.
void RegisterPlant(const std::string& name, PlantFactory factory);

/// Names of the registered plants (the values `plant:` accepts), in registration order.
std::vector<std::string> PlantNames();

/// Creates the campaign's plant. Throws InputError for a plant this build does not have.
std::unique_ptr<Plant> MakePlant(const Campaign& campaign);

/// The fault channels the campaign's plant declares.
std::vector<std::string> PlantChannels(const Campaign& campaign);

/// Repository root (for files the robot spec names relative to it, such as the URDF).
std::string RepositoryRoot();

/// The option sections of every registered plant, at their defaults (a campaign's initial set).
PlantOptionSet DefaultPlantOptions();

/// Loads and validates every plant section of `spec` with the plant that owns it and returns
/// the robot spec's resolved JSON (each registered plant's section resolved, defaults
/// included, present or not). A section no plant owns is an InputError naming the file and
/// the key; `origin` names the spec in cross-field errors.
nlohmann::json ResolveRobotSpec(const RobotSpec& spec, const std::string& origin);

/// Holds a campaign's plant option sections (see Campaign). `lipm` is a transitional alias of
/// the section "lipm" (converts to the section's type) for code that still names it; new code
/// reads plant_options.
class CampaignPlantOptions {
 public:
  class SectionAlias {
   public:
    SectionAlias(const PlantOptionSet* set, const char* key) : set_(set), key_(key) {}
    template <class T>
    operator const T&() const {  // NOLINT(google-explicit-constructor)
      return set_->Get<T>(key_);
    }

   private:
    const PlantOptionSet* set_;
    const char* key_;
  };

  PlantOptionSet plant_options = DefaultPlantOptions();
  SectionAlias lipm{&plant_options, "lipm"};

  CampaignPlantOptions() = default;
  CampaignPlantOptions(const CampaignPlantOptions& o) : plant_options(o.plant_options) {}
  CampaignPlantOptions& operator=(const CampaignPlantOptions& o) {
    plant_options = o.plant_options;
    return *this;
  }
};

}  // namespace gaitproof
