// The URDF loader: the shipped model loads; every malformed, hostile or unphysical variant of it
// is refused with an InputError naming the file and what is wrong, before it reaches the model.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "plants/gtx3/gtx3_plant.h"
#include "plants/gtx3/robot_model.h"
#include "walk_util.h"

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

TEST_CASE("The URDF's visual geometry changes neither the model nor the plant's behaviour", "[gtx3][urdf]") {
  const std::string text = ShippedText();
  REQUIRE(text.find("<visual>") != std::string::npos);
  const std::string stripped = std::regex_replace(text, std::regex("<visual>[\\s\\S]*?</visual>"), "");
  REQUIRE(stripped.find("<visual>") == std::string::npos);
  const std::string path = Mutated("no_visuals", text, stripped);
  const RobotModel a = LoadRobotModel(kShipped), b = LoadRobotModel(path);
  REQUIRE(a.links.size() == b.links.size());
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    const ModelLink &x = a.links[i], &y = b.links[i];
    CHECK(x.name == y.name);
    CHECK(x.parent == y.parent);
    CHECK(x.X_PJ.matrix() == y.X_PJ.matrix());
    CHECK(x.axis_L == y.axis_L);
    CHECK(x.mass_kg == y.mass_kg);
    CHECK(x.com_L == y.com_L);
    CHECK(x.inertia_com_L == y.inertia_com_L);
    REQUIRE(x.spheres.size() == y.spheres.size());
    for (std::size_t s = 0; s < x.spheres.size(); ++s) {
      CHECK(x.spheres[s].centre_L == y.spheres[s].centre_L);
      CHECK(x.spheres[s].radius_m == y.spheres[s].radius_m);
    }
  }
  REQUIRE(a.joints.size() == b.joints.size());
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    CHECK(a.joints[i].lower_rad == b.joints[i].lower_rad);
    CHECK(a.joints[i].upper_rad == b.joints[i].upper_rad);
    CHECK(a.joints[i].effort_Nm == b.joints[i].effort_Nm);
  }
  // Three seconds of walking on each: the same trajectory to the last bit.
  Gtx3RobotSpec spec = gtx3_test::Spec();
  spec.multibody.urdf = path;
  auto plain = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  const VelocityCommand v{0.1, 0.0, 0.0};
  const gtx3_test::WalkResult with = gtx3_test::Walk(v, 3.0, 1.0);
  const gtx3_test::WalkResult without = gtx3_test::Walk(v, 3.0, 1.0, plain.get());
  CHECK(with.com_end_W == without.com_end_W);
  CHECK(with.step_times_s == without.step_times_s);
  CHECK(with.min_cop_margin_m == without.min_cop_margin_m);
  CHECK(with.max_fb_err_m == without.max_fb_err_m);
  CHECK(with.cop_samples == without.cop_samples);
}
