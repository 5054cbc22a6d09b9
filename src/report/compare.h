#pragma once
/// `gaitproof compare BASELINE RESULTS.db [--alpha A] [--out DIR]` (docs/monitors.md §5.2):
/// tonight's run against a baseline (another results database or a baseline JSON), per requirement
/// and per impulse bin.
///
/// * Refuses (InputError) runs of different worlds (report/world.h WorldOf of analysis.h
///   ProtocolOf), naming each differing key. The system under test (the controller,
///   robot.limits, robot.gait and the robot's software) may differ: that is what is compared,
///   and each changed key is named.
/// * Per row: the failure counts, Fisher's exact one-sided p_> ("tonight worse", the gate) and
///   two-sided p; per requirement also the change in worst margin, McNemar's exact test on the
///   episodes both runs share (same seed and index = same scenario) and the newly failing
///   episode indices, each with its replay command.
/// * Multiple comparisons: Holm's step-down adjustment over the whole family (every requirement
///   and every impulse bin with episodes on both sides) controls the family-wise error at α.
///   A regression is a row whose Holm-adjusted p_> ≤ α; the command then exits 1.
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "report/baseline.h"
#include "stats/stats.h"

namespace gaitproof {

/// A paired comparison of one per-episode quantity over the shared episodes: Wilcoxon's
/// signed-rank test on the differences oriented so that positive means "tonight is worse".
struct PairedShift {
  std::int64_t pairs{0};        ///< shared episodes with a finite value on both sides
  double median_change{0.0};    ///< median of (tonight − baseline), in the quantity's unit
  double mean_change{0.0};      ///< mean of (tonight − baseline), in the quantity's unit
  stats::WilcoxonResult test;   ///< p_greater: tonight worse
};

struct CompareRow {
  std::string kind;   ///< "requirement" or "impulse bin"
  std::string label;  ///< requirement id or "[lo, hi) N·s"
  std::string unit;
  std::int64_t k_base{0}, n_base{0}, k_new{0}, n_new{0};
  stats::FisherResult fisher;
  double p_holm{1.0};  ///< Holm-adjusted one-sided p_>
  bool regression{false};
  std::optional<double> worst_base, worst_new;  ///< worst margins (requirements only)
  std::optional<stats::McNemarResult> mcnemar;  ///< on shared indices (requirements only)
  /// Requirements, when both sides carry per-episode values: the worst margin (lower is worse)
  /// and the fraction of the episode in violation (higher is worse). Reported; not gated.
  std::optional<PairedShift> margin_shift, violation_shift;
  /// The margin gate (requirements with paired worst margins): Holm-adjusted (over the
  /// requirements) one-sided Wilcoxon p that tonight's worst margins are lower, the effect (the
  /// mean paired worsening over the baseline's interquartile range of worst margins: a mean,
  /// so that a regression confined to a few episodes, which leaves the median at 0, counts;
  /// infinite when that range is 0 and something worsened) and the verdict: p_holm_margin ≤ α and effect ≥
  /// Comparison::margin_effect.
  double p_holm_margin{1.0};
  double margin_effect{0.0};
  bool margin_regression{false};
  std::vector<std::int64_t> newly_failing;      ///< fail now, passed before (shared indices)
  std::vector<std::int64_t> newly_passing;
};

struct Comparison {
  RunSide baseline;
  RunSide tonight;
  std::string tonight_db;
  double alpha{0.05};
  std::int64_t shared_episodes{0};
  /// "path: baseline vs tonight" of the system under test (controller, robot.limits and the
  /// system-under-test keys of the protocol, report/world.h), informational.
  std::vector<std::string> allowed_differences;
  /// The dotted paths of the changed system-under-test keys ("controller.period_s",
  /// "robot.multibody.servo.kp_Nm_per_rad", ...).
  std::vector<std::string> changed_keys;
  std::vector<CompareRow> rows;
  /// The smallest effect the margin gate flags (CompareRow::margin_effect).
  double margin_effect{0.0};
  bool rate_regression{false};    ///< the failure-rate gate (Fisher, Holm)
  bool margin_regression{false};  ///< the margin gate (Wilcoxon on paired worst margins, Holm)
  bool regression{false};         ///< either gate
};

/// Throws InputError naming every differing key of the world (at most 20) unless the worlds of
/// the two sides (report/world.h WorldOf of their protocols) are equal.
void CheckSameProtocol(const RunSide& baseline, const RunSide& tonight);

/// Compares; `tonight` must come from `tonight_analysis` (its impulse bins are recounted with
/// the baseline's edges). Throws InputError for α outside (0, 1) or different protocols.
Comparison Compare(const RunSide& baseline, const CampaignAnalysis& tonight_analysis, double alpha,
                   double margin_effect = 0.0);

/// Reads BASELINE: a results database (by its SQLite header) or a baseline JSON.
RunSide LoadBaseline(const std::string& file);

std::string CompareMarkdown(const Comparison& c, std::size_t list_limit);
std::string CompareHtml(const Comparison& c);

struct CompareOptions {
  std::string baseline;
  std::string results_db;
  double alpha{0.05};
  std::string out_dir;  ///< empty: the folder of results_db
  /// Compare incomplete databases (killed, interrupted or still being written) all the same.
  bool allow_incomplete{false};
  double margin_effect{0.0};  ///< Comparison::margin_effect
};

/// compare.json ("format": "gaitproof-compare-1"): both sides, the gates, the changed
/// system-under-test keys and every row.
nlohmann::json CompareJson(const Comparison& c);

/// Runs the command: writes compare.md, compare.html and compare.json, prints the Markdown (lists shortened)
/// to `out`, returns 1 on a significant regression, 0 otherwise.
int RunCompare(const CompareOptions& options, std::ostream& out);

}  // namespace gaitproof
