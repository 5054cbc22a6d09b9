#pragma once
/// The report subcommands of the gaitproof command line over src/report, which knows no command
/// line: `report`, `certify`, `compare`, `diff` and `history append|report`. The CLI owns
/// main(); it registers these and maps exceptions to exit codes (InputError → 2,
/// RuntimeFailure → 3).
///
///   gaitproof report  DB [--out DIR] [--baseline FILE]
///   gaitproof certify DB [--spec FILE] [--json]                exit 0 certified, 1 not
///   gaitproof compare BASELINE RESULTS.db [--alpha A] [--out DIR]   exit 1 on a regression
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "store/trace.h"

namespace gaitproof {

struct ReportHooks {
  /// Replays episode `index` of the database at `db_path` and returns its trace (the report of
  /// the worst episode, the triage of `diff`). May be empty: the report then says the trace is
  /// unavailable.
  std::function<Trace(const std::string& db_path, std::int64_t index)> replay_trace;
};

/// Adds the report subcommands to `app`. Their callbacks set `exit_code` (0 or 1) and let
/// InputError / RuntimeFailure propagate out of app.parse().
void RegisterReportCommands(CLI::App& app, const ReportHooks& hooks, int& exit_code);

}  // namespace gaitproof
