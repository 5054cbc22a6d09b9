#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "engine/campaign.h"
#include "engine/engine_test_util.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;
using gaitproof::testing::WriteCampaign;

namespace {
const char* kBase =
    "name: unit\nplant: lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\nduration_s: 4.0\n"
    "episodes: 4\nseed: 3\n";
}

TEST_CASE("The shipped campaigns load, validate and hash stably") {
  const std::string root = GAITPROOF_SOURCE_DIR;
  for (const char* f : {"/campaigns/smoke_lipm.yaml", "/campaigns/paper_lipm.yaml",
                        "/campaigns/paper_lipm_open_loop.yaml"}) {
    const Campaign c = LoadCampaign(root + f);
    const Campaign again = LoadResolvedCampaign(ResolvedJson(c), "resolved");
    CHECK(ConfigHash(again) == ConfigHash(c));
    CHECK(ResolvedJson(again) == ResolvedJson(c));
  }
  const Campaign paper = LoadCampaign(root + "/campaigns/paper_lipm.yaml");
  CHECK(paper.faults.size() == 1);
  CHECK(paper.faults[0].trigger.every == TriggerSpec::Every::kGaitCycle);
  CHECK(paper.faults[0].trigger.from_s == 4.8);
  CHECK(paper.faults[0].push().force_N.x.Is<dist::Uniform>());
  CHECK(paper.faults[0].push().force_N.z.Max() == 10.0);
  CHECK(paper.faults[0].push().pulse_s.Min() == 0.05);
}

TEST_CASE("Campaign errors name the file, the key and what was expected") {
  const auto dir = ScratchDir("campaign_errors");
  auto expect_error = [&](const std::string& body, const std::string& key, const std::string& what) {
    const std::string path = WriteCampaign(dir, "c.yaml", body);
    INFO(body);
    CHECK_THROWS_WITH(LoadCampaign(path), Catch::Contains(path) && Catch::Contains(key) &&
                                              Catch::Contains(what));
  };
  expect_error(std::string(kBase) + "episods: 3\n", "episods", "unknown key");
  expect_error(std::string(kBase) + "duration_s: 4.0\n", "duration_s", "duplicate key");
  expect_error("name: unit\nplant: lipm\ngait:\n  - {until_s: 4.0}\nduration_s: long\n", "duration_s",
               "expected a number > 0");
  expect_error("name: unit\nplant: lipm\ngait:\n  - {until_s: 4.0}\nduration_s: .nan\n", "duration_s",
               "expected a number > 0");
  expect_error(std::string(kBase) + "controller: {period_s: -0.1}\n", "controller.period_s", "expected");
  expect_error(std::string(kBase) + "controller: {kind: pid}\n", "controller.kind", "capture_step");
  expect_error(std::string(kBase) + "faults:\n  - {channel: imu.gyro, trigger: {at_s: 1.0}}\n",
               "faults[0].channel", "no fault channel 'imu.gyro'");
  expect_error(std::string(kBase) + "faults:\n  - {channel: push.com, trigger: {at_s: 1.0, every: step}}\n",
               "faults[0].trigger", "exactly one of");
  expect_error(std::string(kBase) + "faults:\n  - {channel: push.com, trigger: {at_s: 1.0}, force_N: {x: {uniform: [3, 1]}}}\n",
               "faults[0].force_N.x.uniform", "lo <= hi");
  expect_error(std::string(kBase) + "faults:\n  - {channel: push.com, trigger: {at_s: 1.0}, force_N: {x: {gauss: 1}}}\n",
               "faults[0].force_N.x", "unknown key 'gauss'");
  // A key that is itself a map (fuzz/corpus/campaign/map_as_key.yaml): named at its map.
  expect_error(std::string(kBase) + "faults:\n  - {channel: push.com, trigger: {at_s: 1.0}, force_N: {x: 1.0, {y: 2}: 3}}\n",
               "faults[0].force_N", "a key must be a plain name, got a map");
  expect_error(std::string(kBase) + "[a, b]: 3\n", "", "a key must be a plain name, got a list");
  expect_error("name: unit\nplant: lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.5}\n", "gait[0].vx_mps", "vx_max");
  expect_error("name: unit\nplant: mujoco\ngait:\n  - {until_s: 4.0}\n", "plant", "lipm");
  expect_error("name: unit\nplant: lipm\n", "", "missing required key 'gait'");
  expect_error(std::string(kBase) + "lipm: {rtol: 2}\n", "lipm.rtol", "expected");

  // A missing referenced file names that file.
  const auto path = dir / "missing.yaml";
  {
    std::ofstream out(path);
    out << "name: unit\nplant: lipm\nrobot: nowhere/robot.yaml\nrequirements: r.yaml\ngait:\n  - {until_s: 1.0}\n";
  }
  CHECK_THROWS_WITH(LoadCampaign(path.string()), Catch::Contains("nowhere/robot.yaml") &&
                                                     Catch::Contains("cannot open"));
  CHECK_THROWS_AS(LoadCampaign((dir / "absent.yaml").string()), InputError);
}

TEST_CASE("A robot spec file with an override resolves as a file with those values") {
  const auto dir = ScratchDir("campaign_robot_override");
  const std::string root = GAITPROOF_SOURCE_DIR;
  const std::string shipped = root + "/spec/robots/gtx3.yaml";
  // The same spec with other lateral ZMP limits and servo latency, written out as a file.
  std::string text;
  {
    std::ifstream in(shipped);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const auto replace_line = [&](const std::string& key, const std::string& line) {
    const auto at = text.find(key);
    REQUIRE(at != std::string::npos);
    const auto start = text.rfind('\n', at) + 1;
    text.replace(start, text.find('\n', at) - start, line);
  };
  replace_line("zmp_y_m:", "  zmp_y_m: [-0.0125, 0.0175]");
  replace_line("latency_s:", "    latency_s: 0.017");
  const auto edited = dir / "edited.yaml";
  std::ofstream(edited) << text;

  const std::string body = std::string(kBase) + "requirements: " + root + "/spec/requirements/walking.yaml\n";
  const auto write = [&](const std::string& file, const std::string& body_text) {
    const auto path = dir / file;
    std::ofstream(path) << body_text;
    return path.string();
  };
  const Campaign by_file = LoadCampaign(write("file.yaml", body + "robot: " + edited.string() + "\n"));
  const Campaign by_override = LoadCampaign(write(
      "override.yaml",
      body + "robot:\n  file: " + shipped +
          "\n  override:\n    limits: {zmp_y_m: [-0.0125, 0.0175]}\n    multibody: {servo: {latency_s: 0.017}}\n"));
  const Campaign plain = LoadCampaign(write("plain.yaml", body + "robot: " + shipped + "\n"));
  CHECK(by_override.robot.spec.limits.zmp_y_m.lo == -0.0125);
  CHECK(by_override.robot.spec.limits.zmp_y_m.hi == 0.0175);
  CHECK(by_override.robot.spec.limits.zmp_x_m.hi == plain.robot.spec.limits.zmp_x_m.hi);  // the rest kept
  CHECK(ResolvedJson(by_override) == ResolvedJson(by_file));
  CHECK(ConfigHash(by_override) == ConfigHash(by_file));
  CHECK(ConfigHash(by_override) != ConfigHash(plain));
  // No override, or an empty one, is the file.
  CHECK(ConfigHash(LoadCampaign(write("bare.yaml", body + "robot: {file: " + shipped + "}\n"))) ==
        ConfigHash(plain));
  CHECK(ConfigHash(LoadCampaign(write("empty.yaml", body + "robot: {file: " + shipped +
                                                                     ", override: {}}\n"))) == ConfigHash(plain));

  auto expect_error = [&](const std::string& robot, const std::vector<std::string>& parts) {
    const std::string path = write("bad.yaml", body + "robot: " + robot + "\n");
    INFO(robot);
    try {
      (void)LoadCampaign(path);
      FAIL("loaded");
    } catch (const InputError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(path) != std::string::npos);
      for (const auto& p : parts) CHECK(what.find(p) != std::string::npos);
    }
  };
  expect_error("{file: " + shipped + ", override: {limits: {zmp_y_mm: [-0.02, 0.02]}}}",
               {shipped, "robot.override", "limits", "unknown key 'zmp_y_mm'"});
  expect_error("{file: " + shipped + ", override: {limits: {zmp_y_m: [-0.05, 0.05]}}}",
               {"limits.zmp_y_m", "must lie inside the foot sole"});
  expect_error("{file: " + shipped + ", override: {limits: {zmp_y_m: wide}}}", {"limits.zmp_y_m", "expected"});
  expect_error("{file: " + shipped + ", override: {multibody: {servo: {latency_s: -1}}}}",
               {"multibody.servo.latency_s"});
  expect_error("{file: " + shipped + ", override: [1, 2]}", {"robot.override", "expected a map"});
  expect_error("{file: " + shipped + ", overide: {}}", {"robot", "unknown key 'overide'"});
  expect_error("{file: nowhere/robot.yaml, override: {}}", {"robot.file", "nowhere/robot.yaml", "cannot open"});
  expect_error("{file: [a], override: {}}", {"robot.file", "expected the path"});
}

TEST_CASE("Distributions sample inside their support and are reproducible") {
  Distribution u;
  u.Load(ParseYamlText("{uniform: [-10, 10]}", "d"));
  Distribution n;
  n.Load(ParseYamlText("{normal: {mean: 0, std: 2, min: -1, max: 1}}", "d"));
  Distribution ch;
  ch.Load(ParseYamlText("{choice: [0.05, 0.1]}", "d"));
  RandomStream a(1, 2, "x"), b(1, 2, "x");
  for (int i = 0; i < 1000; ++i) {
    const double x = u.Sample(a);
    REQUIRE(x >= -10.0);
    REQUIRE(x < 10.0);
    REQUIRE(x == u.Sample(b));
    const double y = n.Sample(a);
    REQUIRE(y >= -1.0);
    REQUIRE(y <= 1.0);
    REQUIRE(y == n.Sample(b));
    const double z = ch.Sample(a);
    REQUIRE((z == 0.05 || z == 0.1));
    REQUIRE(z == ch.Sample(b));
  }
  Distribution bad;
  CHECK_THROWS_WITH(bad.Load(ParseYamlText("{normal: {mean: 0, std: 0.1, min: 5, max: 6}}", "d")),
                    Catch::Contains("3 std"));
}

TEST_CASE("Every shipped campaign file loads and validates") {
  namespace fs = std::filesystem;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns")) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    try {
      const Campaign c = LoadCampaign(entry.path().string());
      CHECK(ConfigHash(LoadResolvedCampaign(ResolvedJson(c), "resolved")) == ConfigHash(c));
      ++checked;
    } catch (const InputError& e) {
      // Only a plant left out of this build may excuse a campaign.
      CHECK(std::string(e.what()).find("is not available in this build") != std::string::npos);
    }
  }
  CHECK(checked >= 5);
}

TEST_CASE("A push's length is pulse_s: duration_s on a fault is refused with the new name, and older manifests still load") {
  const auto dir = gaitproof::testing::ScratchDir("campaign_pulse_rename");
  const std::string file = gaitproof::testing::WriteCampaign(
      dir, "old.yaml",
      "name: old\nplant: lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\nduration_s: 4.0\n"
      "faults:\n  - {channel: push.com, trigger: {at_s: 1.0}, force_N: {x: 5, y: 0, z: 0}, duration_s: 0.05}\n");
  CHECK_THROWS_WITH(LoadCampaign(file), Catch::Contains("old.yaml") && Catch::Contains("duration_s") &&
                                            Catch::Contains("pulse_s") && Catch::Contains("episode's length"));
  // A manifest written before the rename names the push's length duration_s.
  const Campaign now = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  nlohmann::json old = ResolvedJson(now);
  old["faults"][0]["duration_s"] = old["faults"][0]["pulse_s"];
  old["faults"][0].erase("pulse_s");
  const Campaign back = LoadResolvedCampaign(old, "old manifest");
  CHECK(back.faults[0].push().pulse_s.Min() == 0.05);
  CHECK(ConfigHash(back) == ConfigHash(now));
}
