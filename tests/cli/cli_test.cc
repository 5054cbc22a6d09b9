// Runs the real `gaitproof` binary: exit codes, messages, and that bad input writes nothing.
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

using gaitproof::cli_testing::Outcome;
using gaitproof::cli_testing::Run;

fs::path Scratch(const std::string& name) { return gaitproof::cli_testing::Scratch("gaitproof_cli_tests", name); }

std::string Root() { return GAITPROOF_SOURCE_DIR; }

std::string WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

const std::string kHeader = "robot: " + Root() + "/spec/robots/gtx3.yaml\nrequirements: " + Root() +
                            "/spec/requirements/walking.yaml\n";

}  // namespace

TEST_CASE("run, export, replay and validate work end to end on the smoke campaign") {
  const auto dir = Scratch("e2e");
  const std::string out = (dir / "out").string();
  const Outcome run = Run("run " + Root() + "/campaigns/smoke_lipm.yaml --out " + out + " --threads 2 --episodes 6 --quiet");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(fs::exists(out + "/results.db"));
  const Outcome exp = Run("export " + out + "/results.db");
  REQUIRE(exp.exit_code == 0);
  std::size_t lines = 0;
  for (char ch : exp.output) lines += ch == '\n';
  CHECK(lines == 6);
  CHECK(exp.output.find("\"index\":0") != std::string::npos);
  CHECK(exp.output.find("wall_time") == std::string::npos);
  const Outcome rep = Run("replay " + out + "/results.db --episode 4 --trace " + (dir / "t.csv").string());
  INFO(rep.output);
  CHECK(rep.exit_code == 0);
  CHECK(rep.output.find("reproduces its database row") != std::string::npos);
  std::ifstream csv(dir / "t.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("t,lambda,t_step,T_nominal_remaining,est_cx,est_vx,est_cy,est_vy,y_offset,dT,L_y,"
                     "x_offset,L_x,true_cx,true_vx,true_cy,true_vy,zmp_x,zmp_y,cp_x,cp_y", 0) == 0);
  // Running again into the same folder is refused, and the database is left alone.
  const Outcome again = Run("run " + Root() + "/campaigns/smoke_lipm.yaml --out " + out + " --quiet");
  CHECK(again.exit_code == 2);
  CHECK(again.output.find("already exists") != std::string::npos);
  CHECK(Run("validate " + Root() + "/campaigns/paper_lipm.yaml").exit_code == 0);
  CHECK(Run("replay " + out + "/results.db --episode 99").exit_code == 2);
  // After the writer and the readers are done the database is one file (no -wal, no -shm).
  CHECK_FALSE(fs::exists(out + "/results.db-wal"));
  CHECK_FALSE(fs::exists(out + "/results.db-shm"));
}

TEST_CASE("Bad input exits 2, names file and key, and writes nothing") {
  const auto dir = Scratch("bad");
  const std::string base = "name: bad\nplant: lipm\ngait:\n  - {until_s: 2.0, vx_mps: 0.0625}\nduration_s: 2.0\nepisodes: 2\n";
  struct Case {
    std::string body, expect;
  };
  const Case cases[] = {
      {base + "seeed: 1\n", "unknown key 'seeed'"},
      {base + "seed: [1]\n", "key 'seed'"},
      {base + "controller: {period_s: 5}\n", "key 'controller.period_s'"},
      {base + "faults:\n  - {channel: push.com, trigger: {at_s: 1}, force_N: {x: .nan}}\n", "key 'faults[0].force_N.x'"},
      {base + "faults:\n  - {channel: push.torso, trigger: {at_s: 1}}\n", "no fault channel 'push.torso'"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string file = WriteFile(dir / ("c" + std::to_string(n++) + ".yaml"), kHeader + c.body);
    const std::string out = (dir / "out").string();
    for (const std::string& cmd : {"run " + file + " --out " + out + " --quiet", "validate " + file}) {
      const Outcome o = Run(cmd);
      INFO(cmd << "\n" << o.output);
      CHECK(o.exit_code == 2);
      CHECK(o.output.find(file) != std::string::npos);
      CHECK(o.output.find(c.expect) != std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
  const Outcome missing = Run("run " + (dir / "nope.yaml").string());
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("nope.yaml") != std::string::npos);
  CHECK(Run("run").exit_code == 2);
  CHECK(Run("frobnicate").exit_code == 2);
  CHECK(Run("run " + Root() + "/campaigns/smoke_lipm.yaml --threads 0").exit_code == 2);
  CHECK(Run("export " + (dir / "none.db").string()).exit_code == 2);
  const std::string notdb = WriteFile(dir / "x.db", "not a database");
  CHECK(Run("export " + notdb).exit_code == 2);
}
