#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_util.h"

using namespace gaitproof::cli_testing;

namespace {

const std::string kRoot = GAITPROOF_SOURCE_DIR;

/// The smoke protocol on the closed-form LIPM with `sweep` (YAML lines) appended.
std::filesystem::path SweptSmoke(const std::filesystem::path& dir, const std::string& name, const std::string& sweep) {
  const auto yaml = dir / (name + ".yaml");
  std::ofstream(yaml) << "name: " << name << "\nplant: lipm\nlipm: {integrator: closed_form}\nrobot: " << kRoot
                      << "/spec/robots/gtx3.yaml\ncontroller: {kind: capture_step, period_s: 0.008}\ngait:\n"
                      << "  - {until_s: 8.0, vx_mps: 0.0625}\nduration_s: 8.0\nepisodes: 24\nseed: 7\nrequirements: " << kRoot
                      << "/spec/requirements/walking.yaml\nfaults:\n  - channel: push.com\n"
                      << "    trigger: {every: gait_cycle, from_s: 1.6}\n"
                      << "    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}\n"
                      << "    pulse_s: 0.05\n" << sweep;
  return yaml;
}

const char* kTwoAxes =
    "sweep:\n"
    "  - name: zmp_y_limit_m\n    paths:\n      - robot.limits.zmp_y_m[1]\n      - -robot.limits.zmp_y_m[0]\n    values: [0.01, 0.02]\n"
    "  - name: force_scale\n    paths:\n      - faults[0].force_N.x\n      - faults[0].force_N.y\n    scale: true\n    values: [0.5, 2.0]\n";

}  // namespace

TEST_CASE("gaitproof sensitivity refuses bad options and campaigns with exit 2 naming them, writing nothing") {
  if (Run("sensitivity --help").exit_code != 0) {
    WARN("this build has no sensitivity (OpenTURNS not found)");
    return;
  }
  const auto dir = Scratch("gaitproof_cli_sensitivity", "bad");
  const std::string swept = SweptSmoke(dir, "swept", kTwoAxes).string();
  const std::string one = SweptSmoke(dir, "one", "sweep:\n  - {path: robot.mass_kg, values: [4.8]}\n").string();
  struct Case {
    std::string campaign, args, named;
  };
  for (const Case& k : {Case{kRoot + "/campaigns/smoke_lipm.yaml", "", "key 'sweep'"},
                        Case{one, "", "sweep[0].values"},
                        Case{swept, "--requirement NOPE-01", "--requirement"},
                        Case{swept, "--size 1", "--size"},
                        Case{swept, "--estimator sobol", "--estimator"},
                        Case{swept, "--bootstrap 1", "--bootstrap"},
                        Case{swept, "--confidence 1.5", "--confidence"},
                        Case{swept, "--threads -1", "--threads"}}) {
    const auto out = dir / "out";
    const auto r = Run("sensitivity " + k.campaign + " --out " + out.string() + " --quiet " + k.args);
    INFO(k.campaign << " " << k.args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(k.named) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("gaitproof sensitivity on the LIPM writes its indices, its page and every episode, and its rows replay") {
  if (Run("sensitivity --help").exit_code != 0) return;
  const auto dir = Scratch("gaitproof_cli_sensitivity", "run");
  const std::string swept = SweptSmoke(dir, "swept", kTwoAxes).string();
  const auto out = dir / "sens";
  const std::int64_t N = 40;
  const auto r = Run("sensitivity " + swept + " --requirement CP-01 --size " + std::to_string(N) +
                     " --bootstrap 50 --seed 2 --quiet --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  REQUIRE(std::filesystem::exists(out / "sensitivity.json"));
  CHECK(std::filesystem::exists(out / "sensitivity.html"));
  std::ifstream f(out / "sensitivity.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  CHECK(j["episodes"].get<std::int64_t>() == N * (2 + 3));
  REQUIRE(j["inputs"].size() == 3);
  CHECK(j["inputs"][2]["input"] == "episode draws");
  CHECK(j["inputs"][1]["lo"].get<double>() == 0.5);
  CHECK(j["inputs"][1]["hi"].get<double>() == 2.0);
  REQUIRE(j["outputs"].size() == 2);
  CHECK(j["outputs"][0]["output"] == "failure");
  CHECK(j["outputs"][1]["output"] == "worst margin");
  CHECK(j["interval"]["confidence"].get<double>() == 0.95);
  CHECK(j["interval"]["bootstrap"].get<std::int64_t>() == 50);
  // The margin varies over the design: its indices are defined, with intervals.
  REQUIRE(j["outputs"][1]["defined"].get<bool>());
  for (const auto& x : j["outputs"][1]["indices"]) {
    CHECK(x["total"]["index"].is_number());
    CHECK(x["total"]["lo"].is_number());
  }
  const std::string html = [&] {
    std::ifstream h(out / "sensitivity.html");
    return std::string(std::istreambuf_iterator<char>(h), {});
  }();
  CHECK(html.find("<svg") != std::string::npos);
  CHECK(html.find("episode draws") != std::string::npos);
  // Rows of A, B and a pick-freeze block each replay at their own axis values.
  for (const std::int64_t row : {std::int64_t{0}, N + 3, 4 * N + 7}) {
    const auto rep = Run("replay " + (out / "results.db").string() + " --episode " + std::to_string(row));
    INFO("row " << row << ": " << rep.output);
    CHECK(rep.exit_code == 0);
    CHECK(rep.output.find("reproduces its database row") != std::string::npos);
  }
  const auto exported = Run("export " + (out / "results.db").string());
  REQUIRE(exported.exit_code == 0);
  CHECK(exported.output.find("\"kind\":\"sensitivity\"") != std::string::npos);
  CHECK(exported.output.find("\"axis_values\"") != std::string::npos);
  // A second run into the same folder is refused, the first kept.
  const auto again = Run("sensitivity " + swept + " --size 4 --quiet --out " + out.string());
  CHECK(again.exit_code == 2);
  CHECK(std::filesystem::exists(out / "results.db"));
}

TEST_CASE("gaitproof sensitivity cut and resumed equals the uninterrupted study, no row twice") {
  if (Run("sensitivity --help").exit_code != 0) return;
  const auto dir = Scratch("gaitproof_cli_sensitivity", "resume");
  const std::string swept = SweptSmoke(dir, "swept", kTwoAxes).string();
  // N = 64: 320 rows, so the cut after the first batch of 256 lands inside the design.
  const std::string args = "sensitivity " + swept + " --requirement CP-01 --size 64 --bootstrap 50 --seed 2 --quiet";
  auto json = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    nlohmann::json j = nlohmann::json::parse(f);
    j.erase("wall_time_s");
    j.erase("replay");  // names the folder
    return j.dump();
  };
  const auto whole = dir / "whole";
  REQUIRE(Run(args + " --out " + whole.string()).exit_code == 0);
  const auto cut = dir / "cut";
  const auto r1 = Run(args + " --threads 2 --stop-after-episodes 200 --out " + cut.string());
  INFO(r1.output);
  CHECK(r1.exit_code == 130);
  CHECK(r1.output.find("interrupted: 256 episodes stored") != std::string::npos);
  CHECK(r1.output.find("--resume") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(cut / "sensitivity.json"));
  // Without --resume the folder is refused; with other options the resume is refused.
  CHECK(Run(args + " --out " + cut.string()).exit_code == 2);
  const auto other = Run("sensitivity " + swept + " --requirement CP-01 --size 64 --bootstrap 50 --seed 3 --quiet --resume --out " +
                         cut.string());
  CHECK(other.exit_code == 2);
  CHECK(other.output.find("cannot resume") != std::string::npos);
  const auto r2 = Run("sensitivity " + swept + " --requirement CP-01 --size 64 --bootstrap 50 --seed 2 --threads 1 --resume --out " +
                      cut.string());
  INFO(r2.output);
  REQUIRE(r2.exit_code == 0);
  CHECK(r2.output.find("resumed: 256 episodes served") != std::string::npos);
  CHECK(json(cut / "sensitivity.json") == json(whole / "sensitivity.json"));
  const auto a = Run("export " + (whole / "results.db").string()), b = Run("export " + (cut / "results.db").string());
  REQUIRE(a.exit_code == 0);
  CHECK(a.output == b.output);
}

TEST_CASE("A stop requested once the design is stored interrupts sensitivity's last phase: exit 130, resumable") {
  if (Run("sensitivity --help").exit_code != 0) {
    WARN("this build has no sensitivity (OpenTURNS not found)");
    return;
  }
  const auto dir = Scratch("gaitproof_cli_sensitivity", "last_phase");
  const std::string swept = SweptSmoke(dir, "swept", kTwoAxes).string();
  // N = 8: 40 rows, all in the first batch; the stop is requested once one episode is stored,
  // so it is seen only after the design, in the phase that computes the indices.
  const std::string args = "sensitivity " + swept + " --requirement CP-01 --size 8 --bootstrap 20 --seed 2 --quiet";
  const auto cut = dir / "cut";
  const auto r1 = Run(args + " --stop-after-episodes 1 --out " + cut.string());
  INFO(r1.output);
  CHECK(r1.exit_code == 130);
  CHECK(r1.output.find("interrupted: 40 episodes stored") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(cut / "sensitivity.json"));
  const auto r2 = Run(args + " --resume --out " + cut.string());
  INFO(r2.output);
  CHECK(r2.exit_code == 0);
  CHECK(std::filesystem::exists(cut / "sensitivity.json"));
}
