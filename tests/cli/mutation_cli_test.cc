// A bad-input trial over every shipped campaign: each campaigns/*.yaml is mutated (an unknown
// key, text for a number, a NaN, values far out of range, a referenced file missing, the file
// truncated, the file empty) and every mutant must exit 2, name the key or the file, and write
// nothing. `validate` takes every mutant; `run` a representative subset (same loading path).
#include <catch2/catch.hpp>

#include "cli/cli_util.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using gaitproof::cli_testing::Outcome;
using gaitproof::cli_testing::Run;

std::string Root() { return GAITPROOF_SOURCE_DIR; }

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Mutant {
  std::string name;
  std::string text;
  std::string expect;  // in the message: the key, or the file
  bool run;            // also tried with `run`
};

/// Replaces the value of the top-level key `key` (a whole line) by `value`.
std::string SetTop(const std::string& text, const std::string& key, const std::string& value) {
  const std::regex line("(^|\n)" + key + ":[^\n]*");
  REQUIRE(std::regex_search(text, line));
  return std::regex_replace(text, line, "$1" + key + ": " + value, std::regex_constants::format_first_only);
}

std::vector<Mutant> Mutants(const std::string& text, const std::string& file) {
  std::vector<Mutant> m;
  m.push_back({"unknown-key", text + "\nzz_unknown_key: 1\n", "unknown key 'zz_unknown_key'", true});
  m.push_back({"text-for-number", SetTop(text, "episodes", "lots"), "key 'episodes'", false});
  m.push_back({"nan", SetTop(text, "duration_s", ".nan"), "key 'duration_s'", true});
  m.push_back({"negative-seed", SetTop(text, "seed", "-3"), "key 'seed'", false});
  m.push_back({"episodes-out-of-range", SetTop(text, "episodes", "1e13"), "key 'episodes'", false});
  m.push_back({"duration-out-of-range", SetTop(text, "duration_s", "1e17"), "duration_s", false});
  m.push_back({"missing-file", SetTop(text, "requirements", "../spec/requirements/no_such_set.yaml"), "no_such_set.yaml", true});
  const auto cut = text.find("\nrequirements:");
  REQUIRE(cut != std::string::npos);
  m.push_back({"truncated", text.substr(0, cut + 6), file, false});
  m.push_back({"empty", "", file, true});
  return m;
}

}  // namespace

TEST_CASE("Every shipped campaign, mutated, is refused with exit 2, the key or file named, nothing written") {
  const fs::path work = gaitproof::cli_testing::Scratch("gaitproof_cli_mutation", "trial");
  // Relative references (../spec/..., the robot's URDF, envelopes/...) resolve as from campaigns/.
  for (const char* entry : {"spec", "plants"}) fs::create_directory_symlink(fs::path(Root()) / entry, work / entry);
  fs::create_directories(work / "campaigns");
  // The measured envelopes the stress campaigns draw from (campaigns/envelopes/).
  fs::create_directory_symlink(fs::path(Root()) / "campaigns" / "envelopes", work / "campaigns" / "envelopes");
  std::vector<fs::path> campaigns;
  for (const auto& e : fs::directory_iterator(fs::path(Root()) / "campaigns"))
    if (e.path().extension() == ".yaml") campaigns.push_back(e.path());
  std::sort(campaigns.begin(), campaigns.end());
  REQUIRE(campaigns.size() >= 10);
  const std::string out = (work / "out").string();
  int tried = 0;
  for (const auto& original : campaigns) {
    const std::string text = ReadText(original);
    const std::string stem = original.stem().string();
    // The unmutated copy is valid: the mutation, not the copying, is what is refused.
    {
      const fs::path copy = work / "campaigns" / (stem + ".yaml");
      std::ofstream(copy, std::ios::binary) << text;
      const Outcome o = Run("validate " + copy.string());
      INFO(copy << "\n" << o.output);
      REQUIRE(o.exit_code == 0);
    }
    for (const auto& m : Mutants(text, stem + "." )) {
      const fs::path file = work / "campaigns" / (stem + "." + m.name + ".yaml");
      std::ofstream(file, std::ios::binary) << m.text;
      const std::string expect = m.expect == stem + "." ? file.string() : m.expect;
      std::vector<std::string> cmds = {"validate " + file.string()};
      // `run` on the LIPM smoke campaign and one multibody campaign: the same loading path.
      if (m.run && (stem == "smoke_lipm" || stem == "gait_turn_gtx3"))
        cmds.push_back("run " + file.string() + " --out " + out + " --quiet");
      for (const auto& cmd : cmds) {
        const Outcome o = Run(cmd);
        INFO(cmd << "\n" << o.output);
        CHECK(o.exit_code == 2);
        CHECK(o.output.find(file.string()) != std::string::npos);
        CHECK(o.output.find(expect) != std::string::npos);
        CHECK_FALSE(fs::exists(out));
        ++tried;
      }
    }
  }
  CHECK(tried >= 100);
}
