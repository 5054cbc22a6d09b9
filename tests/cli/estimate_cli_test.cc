#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_util.h"

using namespace gaitproof::cli_testing;

namespace {

const std::string kRoot = GAITPROOF_SOURCE_DIR;

std::string Smoke() { return kRoot + "/campaigns/smoke_lipm.yaml"; }

/// The smoke campaign with `force_x` as the x force component's distribution.
std::filesystem::path SmokeWith(const std::filesystem::path& dir, const std::string& name, const std::string& force_x,
                                const std::string& extra = "") {
  const auto yaml = dir / (name + ".yaml");
  std::ofstream(yaml) << "name: " << name << "\nplant: lipm\nrobot: " << kRoot << "/spec/robots/gtx3.yaml\n"
                      << "controller: {kind: capture_step, period_s: 0.008}\ngait:\n  - {until_s: 8.0, vx_mps: 0.0625}\n"
                      << "duration_s: 8.0\nepisodes: 24\nseed: 7\nrequirements: " << kRoot << "/spec/requirements/walking.yaml\n"
                      << "faults:\n  - channel: push.com\n    trigger: {every: gait_cycle, from_s: 1.6}\n"
                      << "    force_N: {x: " << force_x << ", y: {uniform: [-10, 10]}, z: 0.0}\n    pulse_s: 0.05\n" << extra;
  return yaml;
}

}  // namespace

TEST_CASE("gaitproof estimate refuses bad options and campaigns with exit 2 naming them, writing nothing") {
  if (Run("estimate --help").exit_code != 0) {
    WARN("this build has no estimate (OpenTURNS not found)");
    return;
  }
  const auto dir = Scratch("gaitproof_cli_estimate", "bad");
  struct Case {
    std::string campaign, args, named;
  };
  const std::string smoke = Smoke();
  const std::string choice = SmokeWith(dir, "choice", "{choice: [-5, 5]}").string();
  const std::string optional = SmokeWith(dir, "optional", "{uniform: [-10, 10]}", "    probability: 0.5\n").string();
  for (const Case& k : {Case{smoke, "--requirement NOPE-01", "--requirement"},
                        Case{smoke, "--requirement FALL-01 --method importance", "--method"},
                        Case{smoke, "--requirement FALL-01 --budget 0", "--budget"},
                        Case{smoke, "--requirement FALL-01 --per-level 1", "--per-level"},
                        Case{smoke, "--requirement FALL-01 --per-level 500 --budget 100", "--per-level"},
                        Case{smoke, "--requirement FALL-01 --p0 0.3", "--p0"},
                        Case{smoke, "--requirement FALL-01 --p0 0.6 --method nais", "--p0"},
                        Case{kRoot + "/campaigns/paper_lipm.yaml", "--requirement CP-01 --method nais", "30 random dimensions"},
                        Case{choice, "--requirement FALL-01", "faults[0].pushes[k].force_N.x"},
                        Case{optional, "--requirement FALL-01", "faults[0]"}}) {
    const auto out = dir / "out";
    const auto r = Run("estimate " + k.campaign + " --out " + out.string() + " --quiet " + k.args);
    INFO(k.args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(k.named) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("gaitproof estimate writes the estimate, its page and every episode, and certify shows it beside the verdict") {
  if (Run("estimate --help").exit_code != 0) return;
  const auto dir = Scratch("gaitproof_cli_estimate", "run");
  const auto out = dir / "est";
  const auto r = Run("estimate " + Smoke() + " --requirement any --method subset --per-level 40 --budget 400 --seed 1 --quiet --out " +
                     out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("not a certificate") != std::string::npos);
  CHECK(std::filesystem::exists(out / "estimate.json"));
  CHECK(std::filesystem::exists(out / "estimate.html"));
  {
    // Subset simulation gives plain MC's episodes for both CoVs; the interval's (fully
    // correlated levels) is the larger CoV, so it needs fewer plain episodes.
    nlohmann::json j;
    std::ifstream(out / "estimate.json") >> j;
    const nlohmann::json& e = j["estimate"];
    if (e["converged"].get<bool>()) {
      REQUIRE(e["plain_mc_episodes_for_same_cov_correlated_levels"].is_number());
      CHECK(e["plain_mc_episodes_for_same_cov_correlated_levels"].get<double>() <=
            e["plain_mc_episodes_for_same_cov"].get<double>());
      CHECK(r.output.find("for the interval's CoV") != std::string::npos);
    }
  }
  const auto exported = Run("export " + (out / "results.db").string());
  REQUIRE(exported.exit_code == 0);
  CHECK(exported.output.find("\"kind\":\"estimate\"") != std::string::npos);
  // certify on a plain run, with the estimate beside it: the verdict and exit code are certify's own.
  const auto run_dir = dir / "run";
  REQUIRE(Run("run " + Smoke() + " --quiet --out " + run_dir.string()).exit_code == 0);
  const auto plain = Run("certify " + (run_dir / "results.db").string());
  const auto with = Run("certify " + (run_dir / "results.db").string() + " --estimate " + (out / "estimate.json").string());
  INFO(with.output);
  CHECK(with.exit_code == plain.exit_code);
  CHECK(with.output.find(plain.output) == 0);
  CHECK(with.output.find("Estimates beside the verdict (evidence, not certificates)") != std::string::npos);
  CHECK(with.output.find("never a substitute") != std::string::npos);
  const auto json = Run("certify " + (run_dir / "results.db").string() + " --json --estimate " + (out / "estimate.json").string());
  CHECK(json.output.find("\"is_certificate\": false") != std::string::npos);
  // A file that is not an estimate is refused naming it.
  const auto bad = Run("certify " + (run_dir / "results.db").string() + " --estimate " + Smoke());
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find(Smoke()) != std::string::npos);
}

TEST_CASE("gaitproof estimate interrupted says how to continue, and --resume ends it as one run would") {
  if (Run("estimate --help").exit_code != 0) return;
  const auto dir = Scratch("gaitproof_cli_estimate", "resume");
  const std::string campaign = std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/paper_lipm_7.9N.yaml";
  const std::string args = "estimate " + campaign + " --requirement FALL-01 --method subset --per-level 100 --budget 400 --seed 3 --quiet";
  const auto whole = dir / "whole", cut = dir / "cut";
  const auto a = Run(args + " --out " + whole.string());
  INFO(a.output);
  REQUIRE((a.exit_code == 0 || a.exit_code == 3));
  const auto r1 = Run(args + " --stop-after-episodes 100 --out " + cut.string());
  INFO(r1.output);
  CHECK(r1.exit_code == 130);
  CHECK(r1.output.find("interrupted: 100 episodes stored") != std::string::npos);
  CHECK(r1.output.find("--per-level 100 --p0 0.1 --seed 3 --out " + cut.string() + " --resume") != std::string::npos);
  CHECK(Run(args + " --out " + cut.string()).exit_code == 2);  // without --resume: refused
  const auto r2 = Run(args + " --threads 1 --resume --out " + cut.string());
  INFO(r2.output);
  CHECK(r2.exit_code == a.exit_code);
  const auto first_line = [](const std::string& s) { return s.substr(0, s.find('\n')); };
  CHECK(first_line(r2.output) == first_line(a.output));  // the same estimate, episodes and failures
  const auto ea = Run("export " + (whole / "results.db").string()), eb = Run("export " + (cut / "results.db").string());
  REQUIRE(ea.exit_code == 0);
  CHECK(ea.output == eb.output);
}
