#pragma once
/// The history of the nightly runs across builds (store/history_store.h holds it):
///
///   gaitproof history append HISTORY.db RESULTS.db...   one build: a summary of each run
///   gaitproof history report HISTORY.db --out DIR       DIR/nightly.html and DIR/nightly.json
///
/// A run's summary (`HistorySummary`): campaign, plant, seed, config hash, the protocol without
/// the seed (runs of the same protocol at fresh seeds are comparable), controller and
/// robot.limits, code version, creation date, episodes and survival, per requirement k of n,
/// the worst margin and the failing episode indices, the summed episode wall time, the absolute
/// path of the database (for replay commands).
///
/// The report, per campaign name (different names are different series, never merged), over
/// the last `builds` builds:
/// * survival and each requirement's failure rate per build with two-sided Clopper-Pearson
///   bands, worst margins, runtime;
/// * regression flags: each build against the build before it in its series, when both follow
///   the same protocol (seed aside) and judge the same requirements: the gate of `compare`
///   (Fisher's exact one-sided p_> per row, rows = survival and every requirement, Holm over the
///   rows, flagged at Holm p ≤ alpha); when both ran the same seed the episodes are paired and
///   McNemar's exact test and the newly failing / newly passing episodes are reported beside it.
///   A build significantly better than the one before (Holm p_< ≤ alpha) is marked improved;
/// * the regression in effect: the last flagged build with no improvement after it (the first
///   build at which the regression appeared);
/// * the failure age of each episode failing in the latest build: since which build it has
///   failed without a break (over consecutive builds of the same seed and protocol);
/// * the newly failing and newly passing episodes of the latest build, with replay commands and
///   (`history report --replay-pages`) links to their replay pages.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "report/analysis.h"
#include "report/replay_page.h"
#include "stats/stats.h"
#include "store/history_store.h"

namespace gaitproof {

/// The summary of one run that a history keeps. `episode_time_s`: the summed wall time of its
/// episodes.
nlohmann::json HistorySummary(const CampaignAnalysis& a, double episode_time_s);

/// One row of a build-to-build comparison.
struct HistoryRow {
  std::string label;  ///< "survival" or a requirement id
  std::int64_t k_prev{0}, n_prev{0}, k{0}, n{0};
  stats::FisherResult fisher;
  double p_holm_worse{1.0}, p_holm_better{1.0};
  std::optional<stats::McNemarResult> mcnemar;  ///< paired builds only
  std::vector<std::int64_t> newly_failing, newly_passing;  ///< paired builds only
};

/// One build of one campaign.
struct HistoryPoint {
  HistoryEntry entry;
  bool comparable{false};  ///< with the previous point of its series
  std::string not_comparable_reason;
  bool paired{false};      ///< same seed as the previous point
  std::vector<HistoryRow> rows;
  bool regression{false};
  bool improved{false};
};

struct FailureAge {
  std::string requirement;
  std::int64_t episode{0};
  std::int64_t since_build{0};
  std::int64_t builds{0};  ///< consecutive builds failing, the latest included
};

struct HistorySeries {
  std::string campaign;
  std::vector<HistoryPoint> points;  ///< by build
  std::optional<std::int64_t> regression_since;  ///< first build of the regression in effect
  std::vector<FailureAge> ages;      ///< of the latest point, oldest first
};

/// Groups entries by campaign name and compares each build with the one before it.
std::vector<HistorySeries> AnalyzeHistory(const std::vector<HistoryEntry>& entries, double alpha);

/// The nightly page. With `links`, the latest build's newly failing episodes and the failing
/// episodes of the failure-age table link their replay pages, one ReplayLinks per campaign that
/// links any, in `replay/<campaign>/` beside the page (`page_dir`; docs/replay.md §3), at most 20
/// per campaign.
std::string NightlyHtml(const std::vector<HistorySeries>& series, const std::string& history_path,
                        double alpha, std::int64_t builds_shown, std::vector<ReplayLinks>* links = nullptr,
                        const std::string& page_dir = ".");
nlohmann::json NightlyJson(const std::vector<HistorySeries>& series, double alpha);

struct HistoryAppendOptions {
  std::string history_db;
  std::vector<std::string> results;
  bool allow_incomplete{false};
};
/// Reads every database first (InputError naming the one that is bad: nothing is recorded),
/// then records them as one build. Returns 0.
int RunHistoryAppend(const HistoryAppendOptions& options, std::ostream& out);

struct HistoryReportOptions {
  std::string history_db;
  std::string out_dir;
  double alpha{0.01};
  std::int64_t builds{60};
  /// When set, called once per campaign whose episodes nightly.html links, after the page is
  /// written, with the links and the folder of their pages: the CLI writes the replay pages
  /// there (`history report --replay-pages`). When unset, the command for them is printed.
  std::function<void(const ReplayLinks&, const std::string& folder)> write_replay_pages;
};
/// Writes nightly.html and nightly.json. Returns 1 when the latest build of any campaign is
/// flagged as a regression, 0 otherwise.
int RunHistoryReport(const HistoryReportOptions& options, std::ostream& out);

}  // namespace gaitproof
