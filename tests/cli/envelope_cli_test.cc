#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli_util.h"

using gaitproof::cli_testing::Run;
using gaitproof::cli_testing::Scratch;

namespace {
std::string Smoke() { return std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"; }

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The command printed after "continue with:", with the binary's path in place of its name.
std::string ResumeCommand(const std::string& output) {
  const auto at = output.find("continue with:\n");
  REQUIRE(at != std::string::npos);
  std::string line = output.substr(at + 15);
  line = line.substr(0, line.find('\n'));
  const auto g = line.find("gaitproof ");
  REQUIRE(g != std::string::npos);
  return line.substr(g + 10);
}
}  // namespace

TEST_CASE("gaitproof envelope refuses bad options with exit 2 naming the option, writing nothing") {
  const auto dir = Scratch("gaitproof_cli_envelope", "bad");
  struct Case {
    const char* args;
    const char* named;
  };
  for (const Case& k : {Case{"--directions 0", "--directions"}, Case{"--phases 0", "--phases"},
                        Case{"--resolution 0", "--resolution"}, Case{"--resolution -1", "--resolution"},
                        Case{"--max-impulse -2", "--max-impulse"}, Case{"--max-impulse 0", "--max-impulse"},
                        Case{"--directions -3", "--directions"}, Case{"--phases -1", "--phases"},
                        Case{"--duration -0.1", "--duration"}, Case{"--duration 0", "--duration"}}) {
    const auto out = dir / "out";
    const auto r = Run("envelope " + Smoke() + " --out " + out.string() + " --quiet " + k.args);
    INFO(k.args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(k.named) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  const auto r = Run("envelope " + Smoke() + ".missing --out " + (dir / "o2").string());
  CHECK(r.exit_code == 2);
  CHECK_FALSE(std::filesystem::exists(dir / "o2"));
}

TEST_CASE("gaitproof envelope writes the cells, the database and the figures, and an episode replays") {
  const auto dir = Scratch("gaitproof_cli_envelope", "small");
  const auto out = dir / "env";
  const auto r = Run("envelope " + Smoke() + " --out " + out.string() +
                     " --quiet --directions 3 --phases 1 --resolution 0.1 --max-impulse 3");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("weakest cell") != std::string::npos);
  for (const char* f : {"envelope.csv", "envelope.json", "envelope.html", "results.db"})
    CHECK(std::filesystem::exists(out / f));
  const auto replay = Run("replay " + (out / "results.db").string() + " --episode 2");
  CHECK(replay.exit_code == 0);
  CHECK(replay.output.find("reproduces") != std::string::npos);
  // Each cell's deciding episodes link their replay pages; the printed command writes exactly the
  // pages linked (a build without the page script links none and prints no command).
  const std::string html = Slurp(out / "envelope.html");
  const std::string marker = "replay pages (linked from envelope.html): gaitproof ";
  const auto at = r.output.find(marker);
  if (at == std::string::npos) {
    CHECK(html.find("href=\"replay/") == std::string::npos);
  } else {
    const std::string command = r.output.substr(at + marker.size(), r.output.find('\n', at) - at - marker.size());
    const auto pages = Run(command);
    INFO(pages.output);
    REQUIRE(pages.exit_code == 0);
    std::size_t links = 0;
    for (auto p = html.find("href=\"replay/"); p != std::string::npos; p = html.find("href=\"replay/", p + 1)) {
      const auto begin = p + 6;
      const std::string href = html.substr(begin, html.find('"', begin) - begin);
      INFO(href);
      CHECK(std::filesystem::is_regular_file(out / href));
      ++links;
    }
    // Three cells, each deciding on one survived and (below 3 N·s) one fallen episode.
    CHECK(links >= 3);
    std::size_t written = 0;
    for (const auto& e : std::filesystem::directory_iterator(out / "replay")) written += e.is_regular_file() ? 1 : 0;
    CHECK(written == links);
  }
  // A second envelope into the same folder is refused.
  const auto again = Run("envelope " + Smoke() + " --out " + out.string() + " --quiet --directions 3 --phases 1");
  CHECK(again.exit_code == 2);
  CHECK(again.output.find("already exists") != std::string::npos);
  // Compared with itself: every cell shared, every ratio 1.
  const auto cmp = Run("envelope-compare " + (out / "envelope.json").string() + " " + (out / "envelope.json").string() +
                       " --labels first,second --out " + (dir / "cmp").string());
  INFO(cmp.output);
  CHECK(cmp.exit_code == 0);
  CHECK(cmp.output.find("3 common cells") != std::string::npos);
  CHECK(cmp.output.find("median ratio 1") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "cmp" / "envelope_compare.html"));
  CHECK(std::filesystem::exists(dir / "cmp" / "envelope_compare.csv"));
  const auto missing = Run("envelope-compare " + (out / "envelope.json").string() + " " + (dir / "nope.json").string() +
                           " --out " + (dir / "cmp2").string());
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("nope.json") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "cmp2"));
  const auto labels = Run("envelope-compare " + (out / "envelope.json").string() + " " + (out / "envelope.json").string() +
                          " --labels one --out " + (dir / "cmp3").string());
  CHECK(labels.exit_code == 2);
  CHECK(labels.output.find("--labels") != std::string::npos);
}

TEST_CASE("gaitproof falsify refuses bad options with exit 2 naming the option, and finds a fall on the smoke campaign") {
  if (Run("falsify --help").exit_code != 0) {
    WARN("this build has no falsify (pagmo 2 not found)");
    return;
  }
  const auto dir = Scratch("gaitproof_cli_falsify", "bad");
  struct Case {
    const char* args;
    const char* named;
  };
  for (const Case& k : {Case{"--requirement NOPE-01 --budget 10", "--requirement"},
                        Case{"--requirement FALL-01 --budget 0", "--budget"},
                        Case{"--requirement FALL-01 --budget -4", "--budget"},
                        Case{"--requirement FALL-01 --budget 10 --optimizer annealing", "--optimizer"}}) {
    const auto out = dir / "out";
    const auto r = Run("falsify " + Smoke() + " --out " + out.string() + " --quiet " + k.args);
    INFO(k.args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(k.named) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  const auto out = dir / "found";
  const auto r = Run("falsify " + Smoke() + " --requirement FALL-01 --budget 150 --seed 2 --quiet --out " + out.string());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("falsified at episode") != std::string::npos);
  CHECK(std::filesystem::exists(out / "falsify.json"));
}

TEST_CASE("gaitproof falsify refuses a campaign with nothing to search with exit 2, writing nothing") {
  if (Run("falsify --help").exit_code != 0) return;
  const auto dir = Scratch("gaitproof_cli_falsify", "fixed");
  const std::string root = GAITPROOF_SOURCE_DIR;
  const auto yaml = dir / "fixed.yaml";
  std::ofstream(yaml) << "name: fixed-pushes\nplant: lipm\nrobot: " << root << "/spec/robots/gtx3.yaml\n"
                      << "controller: {kind: capture_step, period_s: 0.008}\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\n"
                      << "duration_s: 4.0\nepisodes: 4\nseed: 1\nrequirements: " << root << "/spec/requirements/walking.yaml\n"
                      << "faults:\n  - channel: push.com\n    trigger: {every: gait_cycle, from_s: 1.6}\n"
                      << "    force_N: {x: 3.0, y: 2.0, z: 0.0}\n    pulse_s: 0.05\n";
  REQUIRE(Run("validate " + yaml.string()).exit_code == 0);
  const auto out = dir / "out";
  const auto r = Run("falsify " + yaml.string() + " --requirement FALL-01 --budget 10 --quiet --out " + out.string());
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("no searchable parameter") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
  // The start phase is a parameter to search.
  const auto ok = Run("falsify " + yaml.string() + " --requirement FALL-01 --budget 5 --search-timing --quiet --out " +
                      (dir / "timing").string());
  CHECK(ok.exit_code == 0);
}

TEST_CASE("gaitproof envelope and falsify interrupted exit 130 and print the resume command, whose output equals an uninterrupted search's") {
  const auto dir = Scratch("gaitproof_cli_envelope", "resume");
  const std::string args = " --quiet --directions 3 --phases 2 --resolution 0.05 --max-impulse 3";
  REQUIRE(Run("envelope " + Smoke() + " --out " + (dir / "whole").string() + args).exit_code == 0);
  const auto cut = Run("envelope " + Smoke() + " --out " + (dir / "cut").string() + args + " --stop-after-episodes 9");
  INFO(cut.output);
  REQUIRE(cut.exit_code == 130);
  CHECK_FALSE(std::filesystem::exists(dir / "cut" / "envelope.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "cut" / ".gaitproof.lock"));
  // Without --resume the folder is refused; with other options the search is refused.
  const auto again = Run("envelope " + Smoke() + " --out " + (dir / "cut").string() + args);
  CHECK(again.exit_code == 2);
  CHECK(again.output.find("--resume") != std::string::npos);
  const auto other = Run("envelope " + Smoke() + " --out " + (dir / "cut").string() +
                         " --quiet --directions 3 --phases 3 --resolution 0.05 --max-impulse 3 --resume");
  CHECK(other.exit_code == 2);
  CHECK(other.output.find("cannot resume") != std::string::npos);
  const auto resumed = Run(ResumeCommand(cut.output));
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK(resumed.output.find("resumed:") != std::string::npos);
  CHECK(Slurp(dir / "cut" / "envelope.csv") == Slurp(dir / "whole" / "envelope.csv"));
  CHECK(Run("export " + (dir / "cut" / "results.db").string()).output ==
        Run("export " + (dir / "whole" / "results.db").string()).output);

  if (Run("falsify --help").exit_code != 0) return;
  const std::string fargs = " --requirement FALL-01 --budget 40 --seed 6 --minimise-impulse --quiet";
  REQUIRE(Run("falsify " + Smoke() + " --out " + (dir / "fwhole").string() + fargs).exit_code == 0);
  const auto fcut = Run("falsify " + Smoke() + " --out " + (dir / "fcut").string() + fargs + " --stop-after-episodes 15");
  INFO(fcut.output);
  REQUIRE(fcut.exit_code == 130);
  CHECK_FALSE(std::filesystem::exists(dir / "fcut" / "falsify.json"));
  REQUIRE(Run(ResumeCommand(fcut.output)).exit_code == 0);
  CHECK(Run("export " + (dir / "fcut" / "results.db").string()).output ==
        Run("export " + (dir / "fwhole" / "results.db").string()).output);
}
