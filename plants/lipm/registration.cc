// The LIPM plant's registration (plants/CMakeLists.txt calls RegisterLipmPlant): its name and
// its option section `lipm:` of a campaign (LipmOptions, written to every resolved campaign).
#include "core/plant_registry.h"
#include "plants/lipm/lipm_plant.h"

namespace gaitproof {

void RegisterLipmPlant(PlantRegistry& registry) {
  PlantRegistration r;
  r.name = "lipm";
  r.make = [](const PlantSetup& s) { return MakeLipmPlant(s.spec, s.options.Get<LipmOptions>("lipm")); };
  r.options_key = "lipm";
  r.default_options = DefaultOptions<LipmOptions>();
  r.exact_lipm_dynamics = true;
  registry.Add(std::move(r));
}

}  // namespace gaitproof
