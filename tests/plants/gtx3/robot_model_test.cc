// The URDF loader: the shipped model loads; every malformed, hostile or unphysical variant of it
// is refused with an InputError naming the file and what is wrong, before it reaches the model.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "plants/gtx3/gtx3_plant.h"
#include "plants/gtx3/robot_model.h"

using namespace gaitproof;
using namespace gaitproof::gtx3;

namespace {

const std::string kShipped = std::string(GAITPROOF_SOURCE_DIR) + "/plants/gtx3/gtx3.urdf";

std::string ShippedText() {
  std::ifstream in(kShipped);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The shipped URDF with the first occurrence of `from` replaced by `to`, written to a file.
std::string Mutated(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ShippedText();
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  const auto dir = std::filesystem::temp_directory_path() / "gaitproof_robot_model_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".urdf")).string();
  std::ofstream(path) << text;
  return path;
}

/// LoadRobotModel(path) throws an InputError whose message names the file and contains `what`.
void Refused(const std::string& path, const std::string& what) {
  try {
    LoadRobotModel(path);
    FAIL("accepted " << path);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find(what) != std::string::npos);
    CHECK(msg.size() < 600);
  }
}

}  // namespace

TEST_CASE("The shipped URDF loads: 13 links, 12 joints, 4.8 kg", "[gtx3][urdf]") {
  const RobotModel m = LoadRobotModel(kShipped);
  CHECK(m.links.size() == 13);
  CHECK(m.joints.size() == 12);
  CHECK(m.TotalMass() == Approx(4.8).epsilon(1e-3));
}

TEST_CASE("A URDF whose values the URDF library cannot read is refused, not changed", "[gtx3][urdf]") {
  Refused(Mutated("ixx_nan", "ixx=\"0.0129\"", "ixx=\"nan\""), "inertia");
  Refused(Mutated("radius_nan", "<sphere radius=\"0.01\"/>", "<sphere radius=\"nan\"/>"), "radius");
  Refused(Mutated("mass_word", "<mass value=\"2.83\"/>", "<mass value=\"heavy\"/>"), "mass");
}

TEST_CASE("Unphysical URDF values are refused, naming the link or joint", "[gtx3][urdf]") {
  Refused(Mutated("ixx_negative", "ixx=\"0.0129\"", "ixx=\"-5\""), "link 'torso': inertia must be positive definite");
  Refused(Mutated("triangle", "ixx=\"0.0129\"", "ixx=\"0.05\""), "triangle inequality");
  Refused(Mutated("mass_huge", "<mass value=\"2.83\"/>", "<mass value=\"1e308\"/>"), "link 'torso': mass");
  Refused(Mutated("inertia_huge", "ixx=\"0.0129\"", "ixx=\"1e308\""), "link 'torso': inertia entries");
  Refused(Mutated("origin_huge", "<origin xyz=\"0 0 0.058\"", "<origin xyz=\"0 0 1e308\""), "origin xyz");
  Refused(Mutated("radius_negative", "<sphere radius=\"0.01\"/>", "<sphere radius=\"-0.01\"/>"),
          "sphere radius");
  Refused(Mutated("no_geometry", "<geometry><sphere radius=\"0.01\"/></geometry>", ""), "geometry");
  Refused(Mutated("limits_inverted", "lower=\"-0.785398\" upper=\"0.785398\"", "lower=\"0.785398\" upper=\"-0.785398\""),
          "joint 'r_hip_yaw': limits");
  Refused(Mutated("effort_zero", "effort=\"6.0\"", "effort=\"0\""), "joint 'r_hip_yaw': effort");
}

TEST_CASE("A fixed joint that closes a loop is refused, not recursed into", "[gtx3][urdf]") {
  const std::string loop =
      "<joint name=\"loop\" type=\"fixed\"><parent link=\"r_foot\"/><child link=\"r_thigh\"/></joint>\n</robot>";
  const std::string path = Mutated("loop", "</robot>", loop);
  Refused(path, "link 'r_thigh' is reached twice: the joints close a loop");
}

TEST_CASE("Deep nesting, special files and directories are refused before parsing", "[gtx3][urdf]") {
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  for (int i = 0; i < 100000; ++i) deep += "</a>";
  Refused(Mutated("deep", "<link name=\"imu_link\"/>", "<link name=\"imu_link\">" + deep + "</link>"),
          "nests elements more than 64 deep");
  Refused("/dev/zero", "not a regular file");
  Refused(std::filesystem::temp_directory_path().string(), "not a regular file");
  Refused("/nonexistent/gtx3.urdf", "no such file");
}

TEST_CASE("A URDF that weighs other than the robot spec's mass is refused by the plant", "[gtx3][urdf]") {
  Gtx3RobotSpec spec = LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
  spec.multibody.urdf = Mutated("torso_28kg", "<mass value=\"2.83\"/>", "<mass value=\"28\"/>");
  try {
    MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
    FAIL("a 28 kg torso was accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find(spec.multibody.urdf) != std::string::npos);
    CHECK(msg.find("mass_kg is 4.8") != std::string::npos);
  }
  spec.multibody.urdf = Mutated("torso_3kg", "<mass value=\"2.83\"/>", "<mass value=\"3.0\"/>");
  CHECK_NOTHROW(MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR));  // 4.97 kg: within 10 %
}
