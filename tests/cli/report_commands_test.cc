// cli/report_commands.h: the report subcommands, registered on a CLI11 app in-process, set the
// exit code and let bad input through as InputError.
#ifdef GAITPROOF_TEST_REPORT_COMMANDS
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/report_commands.h"
#include "core/error.h"
#include "report/test_fixtures.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {
bool Never(std::int64_t) { return false; }
}  // namespace

TEST_CASE("The report commands are wired into a CLI11 app and set the exit code") {
  const std::string dir = FreshDir("commands");
  const std::string db = BuildDb(dir, 3000, 5, Never, Never, SyntheticConfig(3000, 5, 1e-3, 1e-3));
  auto run = [&](std::vector<std::string> args, const ReportHooks& hooks) {
    CLI::App app{"test"};
    app.require_subcommand(1);
    int exit_code = -1;
    RegisterReportCommands(app, hooks, exit_code);
    std::vector<const char*> argv{"gaitproof"};
    for (const auto& a : args) argv.push_back(a.c_str());
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    return exit_code;
  };
  ReportHooks hooks;
  std::string replayed_db;
  hooks.replay_trace = [&](const std::string& path, std::int64_t) {
    replayed_db = path;
    return SyntheticTrace();
  };
  CHECK(run({"certify", db}, hooks) == 0);
  CHECK(run({"certify", db, "--json"}, hooks) == 0);
  CHECK(run({"report", db, "--out", dir + "/out"}, hooks) == 0);
  CHECK(replayed_db == db);
  CHECK(fs::exists(fs::path(dir) / "out" / "report.html"));
  CHECK(run({"compare", db, db, "--alpha", "0.01"}, hooks) == 0);
  CHECK_THROWS_AS(run({"compare", db, db, "--alpha", "2"}, hooks), CLI::ParseError);
  CHECK_THROWS_AS(run({"certify", dir + "/missing.db"}, hooks), InputError);
}
#endif
