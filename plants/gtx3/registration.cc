// The GTX-III plant's registration (plants/CMakeLists.txt calls RegisterGtx3Plant): its name,
// its robot spec section `multibody:` and its provenance entries. Built with or without
// Simbody, so that every build knows the name and resolves the section the same way; only
// making the plant needs GAITPROOF_GTX3_BUILT.
#include "core/plant_registry.h"
#include "plants/gtx3/multibody_spec.h"
#ifdef GAITPROOF_GTX3_BUILT
#include "plants/gtx3/gtx3_plant.h"
#endif

namespace gaitproof {

void RegisterGtx3Plant(PlantRegistry& registry) {
  PlantRegistration r;
  r.name = "gtx3";
#ifdef GAITPROOF_GTX3_BUILT
  r.make = [](const PlantSetup& s) { return MakeGtx3Plant(ToGtx3RobotSpec(s.spec), s.repo_root); };
#endif
  r.robot_section = kMultibodySection;
  r.resolve_robot_section = [](const ConfigNode& section, const std::string& origin) {
    return ToJson(LoadMultibodySpec(section, origin));
  };
  r.provenance = [](nlohmann::json& p) {
#ifdef GAITPROOF_GTX3_BUILT
    p["simbody"] = GAITPROOF_SIMBODY_VERSION;
    p["urdfdom"] = GAITPROOF_URDFDOM_VERSION;
#else
    p["simbody"] = "not built (GTX-III plant off)";
    p["urdfdom"] = "not built (GTX-III plant off)";
#endif
  };
  registry.Add(std::move(r));
}

}  // namespace gaitproof
