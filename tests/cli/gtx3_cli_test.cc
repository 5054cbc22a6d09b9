// The GTX-III plant inside the gaitproof binary, next to the LIPM plant: one short episode
// through the real command line. It guards the link of the two plants' numerical libraries
// (Simbody's bundled CPODES and SUNDIALS share symbol names).
#include <catch2/catch.hpp>

#include "cli/cli_util.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

namespace fs = std::filesystem;

namespace {
[[maybe_unused]] int RunQuiet(const std::string& args, std::string* out) {
  const auto o = gaitproof::cli_testing::Run(args);
  *out += o.output;
  return o.exit_code;
}
}  // namespace

TEST_CASE("gtx3 episodes run through the command line and replay their rows on a fresh plant") {
#ifndef GAITPROOF_TEST_GTX3
  WARN("the GTX-III plant is not built (GAITPROOF_WITH_GTX3=OFF)");
  return;
#else
  const std::string root = GAITPROOF_SOURCE_DIR;
  const auto dir = fs::temp_directory_path() / "gaitproof_cli_tests" / "gtx3";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto campaign = dir / "gtx3_short.yaml";
  std::ofstream(campaign) << "name: gtx3-short\nplant: gtx3\nrobot: " << root
                          << "/spec/robots/gtx3.yaml\nrequirements: " << root
                          << "/spec/requirements/walking.yaml\n"
                             "gait:\n  - {until_s: 1.6, vx_mps: 0.0625}\nduration_s: 1.6\nepisodes: 2\n";
  std::string out;
  REQUIRE(RunQuiet("validate " + root + "/campaigns/paper_gtx3.yaml", &out) == 0);
  const std::string db = (dir / "out" / "results.db").string();
  INFO(out);
  // One worker runs both episodes, so episode 1 runs on a plant that already ran episode 0;
  // replaying it alone on a fresh plant must give the same row (counters included).
  REQUIRE(RunQuiet("run " + campaign.string() + " --out " + (dir / "out").string() + " --threads 1 --quiet", &out) == 0);
  CHECK(RunQuiet("replay " + db + " --episode 1", &out) == 0);
  CHECK(out.find("reproduces its database row") != std::string::npos);
  std::string exported;
  REQUIRE(RunQuiet("export " + db, &exported) == 0);
  CHECK(exported.find("\"status\":\"ok\"") != std::string::npos);
  CHECK(exported.find("\"fell\":false") != std::string::npos);
#endif
}

TEST_CASE("gtx3 campaigns with a robot the plant refuses exit 2, name the file and key, write nothing") {
#ifndef GAITPROOF_TEST_GTX3
  WARN("the GTX-III plant is not built (GAITPROOF_WITH_GTX3=OFF)");
  return;
#else
  const std::string root = GAITPROOF_SOURCE_DIR;
  const auto dir = fs::temp_directory_path() / "gaitproof_cli_tests" / "gtx3_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string spec;
  {
    std::ifstream in(root + "/spec/robots/gtx3.yaml");
    spec.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  auto write_campaign = [&](const std::string& name, const std::string& robot_text) {
    const auto robot = dir / (name + "_robot.yaml");
    std::ofstream(robot) << robot_text;
    const auto campaign = dir / (name + ".yaml");
    std::ofstream(campaign) << "name: " << name << "\nplant: gtx3\nrobot: " << robot.string()
                            << "\nrequirements: " << root
                            << "/spec/requirements/walking.yaml\n"
                               "gait:\n  - {until_s: 1.6, vx_mps: 0.0625}\nduration_s: 1.6\nepisodes: 1\n";
    return std::pair<std::string, std::string>(campaign.string(), robot.string());
  };
  // The joint-space armature needs the semi-implicit stepper.
  {
    const auto [campaign, robot] =
        write_campaign("armature", replace(spec, "method: semi_implicit", "method: cpodes"));
    std::string out;
    CHECK(RunQuiet("validate " + campaign, &out) == 2);
    CHECK(out.find(robot) != std::string::npos);
    CHECK(out.find("multibody.servo.armature_model") != std::string::npos);
    const auto out_dir = dir / "armature_out";
    CHECK(RunQuiet("run " + campaign + " --out " + out_dir.string() + " --quiet", &out) == 2);
    CHECK_FALSE(fs::exists(out_dir));
  }
  // A URDF that does not parse.
  {
    const auto urdf = dir / "broken.urdf";
    std::ofstream(urdf) << "<robot name=\"gtx3\"><link name=\"torso\">";
    const auto [campaign, robot] =
        write_campaign("urdf", replace(spec, "urdf: plants/gtx3/gtx3.urdf", "urdf: " + urdf.string()));
    std::string out;
    CHECK(RunQuiet("validate " + campaign, &out) == 2);
    CHECK(out.find(urdf.string()) != std::string::npos);
    const auto out_dir = dir / "urdf_out";
    CHECK(RunQuiet("run " + campaign + " --out " + out_dir.string() + " --quiet", &out) == 2);
    CHECK_FALSE(fs::exists(out_dir));
  }
#endif
}
