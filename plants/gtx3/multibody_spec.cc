#include "plants/gtx3/multibody_spec.h"

namespace gaitproof {

void ValidateMultibody(const MultibodySpec& multibody, const std::string& origin) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(origin + ": key '" + key + "': " + what);
  };
  const bool semi_implicit = multibody.integrator.method == "semi_implicit";
  if (multibody.servo.armature_model == "joint_space" && !semi_implicit)
    fail("multibody.servo.armature_model",
         "joint_space needs multibody.integrator.method semi_implicit (Simbody's integrators have no "
         "mass-matrix armature)");
  if (multibody.servo.armature_model == "geared_rotor" && semi_implicit)
    fail("multibody.integrator.method",
         "semi_implicit handles no constraints: use multibody.servo.armature_model joint_space, not geared_rotor");
}

MultibodySpec LoadMultibodySpec(const ConfigNode& node, const std::string& origin) {
  MultibodySpec spec;
  if (!node.IsNull()) LoadValue(node, spec, Range::Any());
  ValidateMultibody(spec, origin);
  return spec;
}

Gtx3RobotSpec ToGtx3RobotSpec(const RobotSpec& spec) {
  Gtx3RobotSpec out;
  static_cast<RobotSpec&>(out) = spec;
  const ConfigNode section = spec.plant_sections.Get(kMultibodySection);
  out.multibody = LoadMultibodySpec(section, section.file().empty() ? "robot spec" : section.file());
  return out;
}

Gtx3RobotSpec LoadGtx3RobotSpec(const std::string& file) {
  const RobotSpec spec = LoadRobotSpec(file);
  Gtx3RobotSpec out;
  static_cast<RobotSpec&>(out) = spec;
  out.multibody = LoadMultibodySpec(spec.plant_sections.Get(kMultibodySection), file);
  return out;
}

}  // namespace gaitproof
