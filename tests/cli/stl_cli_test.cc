// Formula requirements from the command line (docs/requirements.md §1, §6): a bad formula in a
// requirement file exits 2 naming the file, the key, the requirement id and the column, before
// anything is written; `gaitproof stl check` over a replayed trace gives the episode's verdict.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_util.h"

using namespace gaitproof::cli_testing;
namespace fs = std::filesystem;

namespace {

std::string Root() { return GAITPROOF_SOURCE_DIR; }

// A smoke campaign whose requirement file holds `formula` as requirement STL-9.
std::string CampaignWith(const fs::path& dir, const std::string& formula, double period_s = 0.008) {
  {
    std::ofstream set(dir / "set.yaml");
    set << "constants: {tol_s: 0.024}\nrequirements:\n"
        << "  - {id: FALL-01, monitor: fall}\n"
        << "  - {id: STL-9, stl: \"" << formula << "\", max_failure_probability: 0.01}\n";
  }
  std::ofstream c(dir / "c.yaml");
  c << "name: stl-cli\nplant: lipm\nrobot: " << Root() << "/spec/robots/gtx3.yaml\n"
    << "controller: {kind: capture_step, period_s: " << period_s << "}\n"
    << "gait:\n  - {until_s: 4.0, vx_mps: 0.0625}\nduration_s: 4.0\nepisodes: 4\nseed: 7\n"
    << "requirements: set.yaml\n"
    << "faults:\n  - channel: push.com\n    trigger: {every: gait_cycle, from_s: 1.6}\n"
    << "    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}\n"
    << "    pulse_s: 0.05\n";
  return (dir / "c.yaml").string();
}

}  // namespace

TEST_CASE("stl: a bad formula exits 2 naming the file, the key, the requirement and the column") {
  const auto dir = Scratch("stl_cli", "errors");
  const std::string out = (dir / "out").string();
  struct Case {
    std::string formula, expected;
  };
  for (const Case& k : {Case{"always (zmp_margin > 0", "column 23: expected ')' to close the '(' at column 8"},
                        Case{"always (zmp_margn > 0)", "column 9: unknown signal 'zmp_margn'; available signals: time_s, com_x_m"},
                        Case{"always zmp_margin == 0", "column 19: expected '<', '<=', '>' or '>='"},
                        Case{"always[0.4,0.2] zmp_margin > 0", "column 7: expected a bound [a, b] with b >= a"},
                        Case{"always eventually[0,0.004] zmp_margin > 0", "finer than the control period 0.008 s"},
                        Case{"always eventually zmp_margin > 0", "column 8: 'eventually' without an upper bound"}}) {
    INFO(k.formula);
    const Outcome r = Run("run " + CampaignWith(dir, k.formula) + " --out " + out + " --quiet");
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("set.yaml") != std::string::npos);
    CHECK(r.output.find("requirements[1].stl") != std::string::npos);
    CHECK(r.output.find("requirement 'STL-9'") != std::string::npos);
    CHECK(r.output.find(k.expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  // `monitor:` and `stl:` together, neither, and a named constant that is not defined.
  {
    std::ofstream set(dir / "set2.yaml");
    set << "requirements:\n  - {id: A, monitor: fall, stl: \"always fall_margin > 0\"}\n";
  }
  const Outcome both = Run("stl check " + (dir / "none.csv").string() + " --requirements " + (dir / "set2.yaml").string() + " --id A");
  CHECK(both.exit_code == 2);
  CHECK(both.output.find("expected either 'monitor' or 'stl'") != std::string::npos);
  const Outcome undefined = Run("run " + CampaignWith(dir, "always zmp_margin > tol") + " --out " + out + " --quiet");
  CHECK(undefined.exit_code == 2);
  CHECK(undefined.output.find("unknown named constant 'tol'; available signals:") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("stl check over a replayed trace prints the episode's verdict of the formula") {
  const auto dir = Scratch("stl_cli", "check");
  const std::string out = (dir / "out").string();
  const std::string campaign = CampaignWith(dir, "always (not historically[0,tol_s] (cp_margin < 0.01))");
  REQUIRE(Run("run " + campaign + " --out " + out + " --quiet --threads 1").exit_code == 0);
  const std::string trace = (dir / "t.csv").string();
  REQUIRE(Run("replay " + out + "/results.db --episode 1 --trace " + trace).exit_code == 0);
  const Outcome exp = Run("export " + out + "/results.db");
  REQUIRE(exp.exit_code == 0);
  const Outcome by_id = Run("stl check " + trace + " --requirements " + (dir / "set.yaml").string() + " --id STL-9");
  INFO(by_id.output);
  CHECK((by_id.exit_code == 0 || by_id.exit_code == 1));
  CHECK(by_id.output.find("robustness at the first sample: ") != std::string::npos);
  CHECK(by_id.output.find("time of the worst point: ") != std::string::npos);
  CHECK(by_id.output.find("first violation: ") != std::string::npos);
  // The same formula written out, with the named constant replaced, gives the same lines.
  const Outcome inline_formula = Run("stl check " + trace + " --formula 'always (not historically[0,0.024] (cp_margin < 0.01))'");
  CHECK(inline_formula.exit_code == by_id.exit_code);
  CHECK(inline_formula.output.substr(inline_formula.output.find("robustness")) ==
        by_id.output.substr(by_id.output.find("robustness")));
  // The printed worst margin is the episode's stored worst margin for STL-9.
  const std::size_t line_start = exp.output.find("\"index\":1,");
  REQUIRE(line_start != std::string::npos);
  const std::string line = exp.output.substr(line_start, exp.output.find('\n', line_start) - line_start);
  const std::size_t v = line.find("\"id\":\"STL-9\"");
  REQUIRE(v != std::string::npos);
  const std::size_t w = line.find("\"worst_margin\":", v);
  const double stored = std::stod(line.substr(w + 15));
  const std::size_t p = by_id.output.find("robustness at the first sample: ") + 32;
  const double printed = std::stod(by_id.output.substr(p));
  CHECK(printed == Approx(stored).epsilon(1e-8));
  // An unknown signal of the trace lists the trace's columns; a bad time column is refused.
  const Outcome unknown = Run("stl check " + trace + " --formula 'always (foo > 0)'");
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.output.find("--formula: column 9: unknown signal 'foo'; available signals: t, lambda") != std::string::npos);
  CHECK(Run("stl check " + trace).exit_code == 2);
  CHECK(Run("stl check " + (dir / "missing.csv").string() + " --formula 'x > 0'").exit_code == 2);
}
