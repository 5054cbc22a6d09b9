#include <catch2/catch.hpp>

#include "core/config.h"
#include "core/robot_spec.h"

using namespace gaitproof;

namespace {
std::string SpecPath() { return std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml"; }
}  // namespace

TEST_CASE("GTX-III spec loads and derives the docs/controller.md §10 constants") {
  const RobotSpec spec = LoadRobotSpec(SpecPath());
  const GaitParameters g = DeriveGait(spec);
  CHECK(g.C == Approx(6.190340257).epsilon(1e-9));
  CHECK(g.tau0 == Approx(0.4));
  CHECK(g.alpha == Approx(0.008347746).epsilon(1e-7));
  CHECK(g.phi == Approx(0.052411004).epsilon(1e-7));
  CHECK(g.vy_max == Approx(0.028863872).epsilon(1e-6));
}

TEST_CASE("Unknown keys, wrong types, out-of-range values and NaN are named errors") {
  auto load = [](const std::string& text) {
    RobotSpec s;
    LoadValue(ParseYamlText(text, "robot.yaml"), s, Range::Any());
    s.Validate("robot.yaml");
    return s;
  };
  CHECK_THROWS_WITH(load("mass_kgg: 4.8\n"), Catch::Contains("robot.yaml") &&
                                                 Catch::Contains("unknown key 'mass_kgg'"));
  CHECK_THROWS_WITH(load("mass_kg: heavy\n"),
                    Catch::Contains("key 'mass_kg'") && Catch::Contains("expected a number > 0"));
  CHECK_THROWS_WITH(load("mass_kg: -1\n"), Catch::Contains("key 'mass_kg'"));
  CHECK_THROWS_WITH(load("mass_kg: .nan\n"), Catch::Contains("key 'mass_kg'"));
  CHECK_THROWS_WITH(load("foot: {length_m: [1]}\n"), Catch::Contains("key 'foot.length_m'"));
  CHECK_THROWS_WITH(load("{mass_kg: 1}: 4.8\n"), Catch::Contains("robot.yaml") && Catch::Contains("a key must be a plain name"));
  CHECK_THROWS_WITH(load("limits: {zmp_x_m: [0.1, -0.1]}\n"), Catch::Contains("limits.zmp_x_m"));
  CHECK_THROWS_WITH(load("gait: {delta_m: 0.01}\n"), Catch::Contains("gait.delta_m"));
  CHECK_NOTHROW(load("mass_kg: 5.0\n"));
  CHECK_THROWS_AS(LoadRobotSpec("/nonexistent/robot.yaml"), InputError);
}

TEST_CASE("Resolved config round-trips through JSON and hashes stably") {
  RobotSpec spec = LoadRobotSpec(SpecPath());
  const nlohmann::json j = ToJson(spec);
  RobotSpec back;
  LoadValue(ParseYamlText(j.dump(), "resolved"), back, Range::Any());
  CHECK(ToJson(back) == j);
  CHECK(Sha256Hex(CanonicalJson(j)) == Sha256Hex(CanonicalJson(ToJson(back))));
  // Known SHA-256 vectors.
  CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  spec.mass_kg = 4.9;
  CHECK(Sha256Hex(CanonicalJson(ToJson(spec))) != Sha256Hex(CanonicalJson(j)));
}

TEST_CASE("A robot spec keeps a plant's section untyped, for the plant to load") {
  const RobotSpec spec = LoadRobotSpec(SpecPath());
  REQUIRE(spec.plant_sections.Has("multibody"));
  const ConfigNode servo = spec.plant_sections.Get("multibody").Child("servo");
  CHECK(servo.path() == "multibody.servo");
  CHECK(servo.file() == SpecPath());
  CHECK(servo.Child("kp_Nm_per_rad").AsDouble() == 30.9);
  const nlohmann::json j = ToJson(spec);
  CHECK(j["multibody"]["servo"]["kp_Nm_per_rad"] == 30.9);
  CHECK(j["multibody"]["servo"]["armature_model"] == "joint_space");
  CHECK(j["multibody"]["imu"]["rate_hz"] == 500);
  CHECK_FALSE(spec.plant_sections.Get("absent").node().IsDefined());
  // A key that is not the spec's own and holds no map is still an unknown key.
  RobotSpec s;
  CHECK_THROWS_WITH(LoadValue(ParseYamlText("multibody: 3\n", "robot.yaml"), s, Range::Any()),
                    Catch::Contains("unknown key 'multibody'"));
}

TEST_CASE("A YAML alias bomb is refused before it expands, naming the file") {
  // Nine levels of ten aliases each: 10^9 nodes once expanded, from under 1 kB of text.
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
    for (int k = 0; k < 9; ++k) text += ", " + p;
    text += "]\n";
  }
  REQUIRE(text.size() < 1000);
  CHECK_THROWS_WITH(ParseYamlText(text, "bomb.yaml"),
                    Catch::Contains("bomb.yaml") && Catch::Contains("more than 100000 YAML nodes"));
  // The same shape at two levels (121 nodes) is ordinary YAML.
  CHECK_NOTHROW(ParseYamlText("a0: &a0 [x, x]\na1: [*a0, *a0]\n", "small.yaml"));
}

TEST_CASE("An alias inside the node it names, or a deep nesting, is refused naming the file") {
  // yaml-cpp loads `&a [*a]` as a cycle: without a bound every reader recursed until the stack
  // overflowed (found by fuzz_campaign).
  for (const char* text : {"&a [*a]\n", "&a {x: *a}\n", "robot: &b [1, *b]\n"})
    CHECK_THROWS_WITH(ParseYamlText(text, "cycle.yaml"),
                      Catch::Contains("cycle.yaml") && Catch::Contains("nests deeper than 200"));
  const std::string deep = std::string(300, '[') + std::string(300, ']');
  CHECK_THROWS_WITH(ParseYamlText(deep, "deep.yaml"), Catch::Contains("deep.yaml") && Catch::Contains("nests deeper"));
  const std::string fine = std::string(150, '[') + std::string(150, ']');
  CHECK_NOTHROW(ParseYamlText(fine, "fine.yaml"));
}

TEST_CASE("A special file or an oversized text is refused as YAML, naming it") {
  CHECK_THROWS_WITH(LoadYamlNode("/dev/zero"), Catch::Contains("/dev/zero") && Catch::Contains("not a regular file"));
  CHECK_THROWS_WITH(LoadYamlNode("/dev/null"), Catch::Contains("/dev/null") && Catch::Contains("not a regular file"));
  CHECK_THROWS_WITH(LoadYamlNode("/tmp"), Catch::Contains("/tmp") && Catch::Contains("directory"));
  const std::string big(kMaxYamlBytes + 1, '#');
  CHECK_THROWS_WITH(ParseYamlText(big, "big.yaml"), Catch::Contains("big.yaml") && Catch::Contains("larger than"));
}
