// `gaitproof run` of a sweep through the binary: sweep.html and sweep.json, a row of the second
// point replays, the judging commands refuse a sweep's database, a bad axis exits 2 naming its
// key and writes nothing.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_util.h"

using namespace gaitproof::cli_testing;

namespace {

const std::string kRoot = GAITPROOF_SOURCE_DIR;

std::filesystem::path SweepCampaign(const std::filesystem::path& dir, const std::string& name, const std::string& sweep) {
  const auto yaml = dir / (name + ".yaml");
  std::ofstream(yaml) << "name: " << name << "\nplant: lipm\nlipm: {integrator: closed_form}\nrobot: " << kRoot
                      << "/spec/robots/gtx3.yaml\n"
                      << "controller: {kind: capture_step, period_s: 0.008}\ngait:\n  - {until_s: 8.0, vx_mps: 0.0625}\n"
                      << "duration_s: 8.0\nepisodes: 20\nseed: 5\nrequirements: " << kRoot << "/spec/requirements/walking.yaml\n"
                      << "faults:\n  - channel: push.com\n    trigger: {every: gait_cycle, from_s: 1.6}\n"
                      << "    force_N: {x: {uniform: [-12, 12]}, y: {uniform: [-12, 12]}, z: 0.0}\n    pulse_s: 0.05\n"
                      << sweep;
  return yaml;
}

const std::string kAxis =
    "sweep:\n  - name: zmp_y_limit_m\n    paths:\n      - robot.limits.zmp_y_m[1]\n      - -robot.limits.zmp_y_m[0]\n"
    "    values: [0.012, 0.015, 0.025]\n";

}  // namespace

TEST_CASE("gaitproof run of a sweep writes sweep.html and sweep.json, replays a row, and certify refuses it") {
  const auto dir = Scratch("gaitproof_cli_sweep", "run");
  const auto yaml = SweepCampaign(dir, "sweep", kAxis);
  const auto out = dir / "out";
  const Outcome r = Run("run " + yaml.string() + " --out " + out.string() + " --quiet");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("60 episodes"));
  REQUIRE(std::filesystem::exists(out / "sweep.html"));
  REQUIRE(std::filesystem::exists(out / "sweep.json"));
  nlohmann::json s;
  std::ifstream(out / "sweep.json") >> s;
  REQUIRE(s["points"].size() == 3);
  CHECK(s["reference_point"] == 1);  // the robot spec's own ±0.015 m
  CHECK(s["points"][1]["values"]["zmp_y_limit_m"] == 0.015);
  std::int64_t total = 0;
  for (const auto& p : s["points"]) {
    CHECK(p["episodes"] == 20);
    total += p["episodes"].get<std::int64_t>();
    CHECK(p["not_surviving"]["paired_with_reference"]["pairs"] == 20);
  }
  CHECK(total == 60);
  // A narrower limit loses episodes, a wider one saves them, paired.
  CHECK(s["points"][0]["survived"].get<int>() <= s["points"][1]["survived"].get<int>());
  CHECK(s["points"][2]["survived"].get<int>() >= s["points"][1]["survived"].get<int>());
  CHECK(s["points"][1]["not_surviving"]["paired_with_reference"]["worse"] == 0);

  const Outcome replay = Run("replay " + (out / "results.db").string() + " --episode 47");
  INFO(replay.output);
  CHECK(replay.exit_code == 0);
  CHECK_THAT(replay.output, Catch::Contains("reproduces its database row"));

  const Outcome certify = Run("certify " + (out / "results.db").string());
  CHECK(certify.exit_code == 2);
  CHECK_THAT(certify.output, Catch::Contains("a sweep of 3 points"));
  const Outcome compare = Run("compare " + (out / "results.db").string() + " " + (out / "results.db").string());
  CHECK(compare.exit_code == 2);
  CHECK_THAT(compare.output, Catch::Contains("sweep"));

  const Outcome report = Run("report " + (out / "results.db").string() + " --out " + (dir / "rep").string());
  CHECK(report.exit_code == 0);
  CHECK(std::filesystem::exists(dir / "rep" / "sweep.html"));
}

TEST_CASE("gaitproof run of a bad sweep exits 2 naming the axis's key and writes nothing") {
  const auto dir = Scratch("gaitproof_cli_sweep", "bad");
  struct Case {
    std::string sweep, named;
  };
  const std::vector<Case> cases = {
      {"sweep:\n  - {path: robot.limits.no_such, values: [1, 2]}\n", "sweep[0].paths[0]"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4.8]}\n", "sweep[0].values"},
      {"sweep:\n  - {path: seed, values: [1, 2]}\n", "cannot be swept"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const auto yaml = SweepCampaign(dir, "bad" + std::to_string(k), c.sweep);
    const auto out = dir / ("out" + std::to_string(k++));
    const Outcome r = Run("run " + yaml.string() + " --out " + out.string() + " --quiet");
    INFO(c.sweep << r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains(yaml.string()));
    CHECK_THAT(r.output, Catch::Contains(c.named));
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(Run("validate " + yaml.string()).exit_code == 2);
  }
  const Outcome e = Run("envelope " + SweepCampaign(dir, "good", kAxis).string() + " --out " + (dir / "env").string());
  CHECK(e.exit_code == 2);
  CHECK_THAT(e.output, Catch::Contains("key 'sweep'"));
}
