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
#include <string>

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
