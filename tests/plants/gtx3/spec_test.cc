// The plant's own robot spec section `multibody:`: loaded and validated here, not in core, with
// errors naming the file and the key.
#include <catch2/catch.hpp>

#include <string>

#include "core/config.h"
#include "plants/gtx3/multibody_spec.h"

using namespace gaitproof;

namespace {
RobotSpec Parse(const std::string& text) {
  RobotSpec s;
  LoadValue(ParseYamlText(text, "robot.yaml"), s, Range::Any());
  return s;
}
}  // namespace

TEST_CASE("The multibody section loads with its defaults and names file and key in errors") {
  const Gtx3RobotSpec shipped = LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
  CHECK(shipped.multibody.servo.armature_model == "joint_space");
  CHECK(shipped.multibody.integrator.method == "semi_implicit");
  CHECK(shipped.mass_kg == 4.8);

  // Absent: all defaults.
  const Gtx3RobotSpec d = ToGtx3RobotSpec(Parse("mass_kg: 5.0\n"));
  CHECK(ToJson(d.multibody) == ToJson(MultibodySpec{}));

  CHECK_THROWS_WITH(ToGtx3RobotSpec(Parse("multibody:\n  servo: {kp_Nm_per_rad: -1}\n")),
                    Catch::Contains("robot.yaml:2") && Catch::Contains("key 'multibody.servo.kp_Nm_per_rad'"));
  CHECK_THROWS_WITH(ToGtx3RobotSpec(Parse("multibody:\n  servoo: {}\n")),
                    Catch::Contains("unknown key 'servoo'"));
  CHECK_THROWS_WITH(LoadMultibodySpec(Parse("multibody:\n  servo: {armature_model: joint_space}\n")
                                          .plant_sections.Get(kMultibodySection),
                                      "robot.yaml"),
                    Catch::Contains("robot.yaml: key 'multibody.servo.armature_model'"));
}
