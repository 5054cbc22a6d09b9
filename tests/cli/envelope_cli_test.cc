#include <catch2/catch.hpp>

#include <filesystem>

#include "cli/cli_util.h"

using gaitproof::cli_testing::Run;
using gaitproof::cli_testing::Scratch;

namespace {
std::string Smoke() { return std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"; }
}  // namespace

TEST_CASE("gaitproof envelope refuses bad options with exit 2 naming the option, writing nothing") {
  const auto dir = Scratch("gaitproof_cli_envelope", "bad");
  struct Case {
    const char* args;
    const char* named;
  };
  for (const Case& k : {Case{"--directions 0", "--directions"}, Case{"--phases 0", "--phases"},
                        Case{"--resolution 0", "--resolution"}, Case{"--resolution -1", "--resolution"},
                        Case{"--max-impulse -2", "--max-impulse"}, Case{"--duration -0.1", "--duration"}}) {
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
  // A second envelope into the same folder is refused.
  const auto again = Run("envelope " + Smoke() + " --out " + out.string() + " --quiet --directions 3 --phases 1");
  CHECK(again.exit_code == 2);
  CHECK(again.output.find("already exists") != std::string::npos);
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
