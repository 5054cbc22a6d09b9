// The MuJoCo GTX-III plant's registration (plants/CMakeLists.txt calls RegisterGtx3MujocoPlant):
// its name, its robot spec section and its provenance. It reads the same `multibody:` section
// as the gtx3 plant (the same robot), so that section is part of its protocol too. Built with
// or without MuJoCo, so that every build knows the name; only making the plant needs
// GAITPROOF_GTX3_MUJOCO_BUILT.
#include "core/plant_registry.h"
#include "plants/gtx3/multibody_spec.h"
#ifdef GAITPROOF_GTX3_MUJOCO_BUILT
#include "plants/gtx3_mujoco/mujoco_physics.h"
#endif

namespace gaitproof {

void RegisterGtx3MujocoPlant(PlantRegistry& registry) {
  PlantRegistration r;
  r.name = "gtx3_mujoco";
#ifdef GAITPROOF_GTX3_MUJOCO_BUILT
  r.make = [](const PlantSetup& s) { return gtx3::MakeGtx3MujocoPlant(ToGtx3RobotSpec(s.spec), s.repo_root); };
  r.provenance = [](nlohmann::json& p) { p["mujoco"] = gtx3::MujocoVersion(); };
#else
  r.provenance = [](nlohmann::json& p) { p["mujoco"] = "not built (MuJoCo not found)"; };
#endif
  r.robot_section = kMultibodySection;
  r.resolve_robot_section = [](const ConfigNode& section, const std::string& origin) {
    return ToJson(LoadMultibodySpec(section, origin));
  };
  registry.Add(std::move(r));
}

}  // namespace gaitproof
