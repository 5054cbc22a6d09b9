#pragma once
/// The report subcommands of the gaitproof command line over src/report, which knows no command
/// line: `report`, `certify`, `compare`, `diff` and `history append|report`. The CLI owns
/// main(); it registers these and maps exceptions to exit codes (InputError → 2,
/// RuntimeFailure → 3).
///
///   gaitproof report  DB [--out DIR] [--baseline FILE]
///   gaitproof certify DB [--spec FILE] [--json]                exit 0 certified, 1 shown to fail, 4 undecided
///   gaitproof certify CAMPAIGN.yaml --until-decided --out DIR [--look N] [--max-episodes N]
///   gaitproof compare BASELINE RESULTS.db [--alpha A] [--out DIR]   exit 1 on a regression
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "store/trace.h"

namespace gaitproof {

struct ReportHooks {
  /// Replays episode `index` of the database at `db_path` and returns its trace (the report of
  /// the worst episode, the triage of `diff`). May be empty: the report then says the trace is
  /// unavailable.
  std::function<Trace(const std::string& db_path, std::int64_t index)> replay_trace;
  /// `certify CAMPAIGN.yaml --until-decided`: runs the campaign until decided and returns the
  /// exit code (0 certified, 1 shown to fail, 4 undecided). Absent in a build without the
  /// engine's analyses: the flag is then refused.
  struct UntilDecided {
    std::string campaign_file, out_dir;
    std::int64_t look_episodes{100}, max_episodes{100000};
    int threads{0};
    std::int64_t seed{-1};  ///< overrides the campaign's seed when >= 0
    bool resume{false}, json{false}, quiet{false};
  };
  std::function<int(const UntilDecided&)> until_decided;
  /// Replays `episodes` of `db` and writes their replay pages into `dir` (beside the same
  /// episodes of `against` when not empty); returns how many reproduce their row
  /// (`history report --replay-pages`).
  std::function<std::size_t(const std::string& db, const std::vector<std::int64_t>& episodes, const std::string& dir,
                            const std::string& against)>
      write_replay_pages;
};

/// Adds the report subcommands to `app`. Their callbacks set `exit_code` (0 or 1) and let
/// InputError / RuntimeFailure propagate out of app.parse().
void RegisterReportCommands(CLI::App& app, const ReportHooks& hooks, int& exit_code);

}  // namespace gaitproof
