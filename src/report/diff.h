#pragma once
/// `gaitproof diff A.db B.db [--out DIR]`: the same scenarios run twice (on two plants, or by two
/// builds), paired episode by episode and compared on outcomes, not on states (the states of a
/// reduced and a multibody model diverge from the first step).
///
/// * Pairing: both databases are sampled runs of one scenario protocol (analysis.h ProtocolOf
///   without the plant: plant, plant_options, each plant's option section and robot section
///   may differ, and so may the controller and robot.limits); episode i of A and episode i of
///   B are the same scenario (same seed and index: the same pushes at the same gait events).
///   Another protocol is refused, naming the keys that differ.
/// * Per requirement, the 2x2 agreement table (both pass, both fail, only A fails, only B
///   fails) and McNemar's exact test on the discordant pairs (two-sided, and one-sided each way).
/// * Triage of every disagreeing episode (a requirement fails on one side only, up to
///   `triage_limit`, the fall requirement's first): both episodes are replayed with their
///   traces and compared from the first push on: the time the capture points (world frame)
///   first lie more than `cp_threshold_m` apart, and the first gait event that differs, in time
///   order: a controller step (support exchange) more than `step_time_tol_s` apart, a foothold
///   (the plant's support ankle after an exchange) more than `foothold_tol_m` apart, a clamp of
///   the controller (step width, step length, lateral or sagittal ZMP offset at its limit) hit
///   in a step on one side only, or the fall (its time and reason). Episodes are grouped by the
///   kind of their first differing event.
/// * diff.json ("format": "gaitproof-diff-1") and diff.html (self-contained, inline SVG, the
///   conventions of report.html): the tables, the triage groups, the pushes that fell only one
///   side by direction and gait phase, and per group an overlay of its first episode on both
///   sides (ground plane, lateral against time) with both replay commands.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "report/analysis.h"
#include "stats/stats.h"
#include "store/trace.h"

namespace gaitproof {

/// Replays episode `index` of the database at `db_path` and returns its trace.
using DiffTraceProvider = std::function<Trace(const std::string& db_path, std::int64_t index)>;

struct DiffThresholds {
  double cp_threshold_m{0.05};
  double step_time_tol_s{0.05};
  double foothold_tol_m{0.02};
};

/// One requirement's agreement table over the paired episodes.
struct AgreementRow {
  std::string id;
  std::int64_t both_pass{0}, both_fail{0}, only_a_fails{0}, only_b_fails{0};
  stats::McNemarResult mcnemar;  ///< b = only B fails, c = only A fails
  double p_only_a_more{1.0};     ///< one-sided: A fails alone more often than B
  std::vector<std::int64_t> only_a, only_b;
};

/// A gait event of one episode, read from its trace.
struct GaitEvent {
  std::string kind;  ///< "step", "foothold", "clamp"
  std::int64_t step{0};  ///< the controller's step (0 = the first after the start)
  double t_s{0.0};
  double x{0.0}, y{0.0};  ///< foothold position (W) for "foothold"
  std::string what;       ///< the clamp's name for "clamp"
};

/// The controller's steps, the plant's footholds and the clamp hits of a trace. `limits` is the
/// resolved robot.limits (zmp_x_m, zmp_y_m, step_width_m, step_length_max_m); without them no
/// clamp is looked for.
std::vector<GaitEvent> GaitEvents(const Trace& trace, const std::optional<LimitsSpec>& limits);

/// The first difference between two paired episodes.
struct TriageResult {
  std::int64_t index{0};
  std::vector<std::string> disagreeing;  ///< requirement ids failing on one side only
  double from_s{0.0};                    ///< A's first push (events compared from it)
  double from_b_s{0.0};                  ///< B's first push
  std::optional<double> cp_divergence_s;
  double cp_max_distance_m{0.0};          ///< over the common time, from from_s
  std::string first_kind;                 ///< "step time", "foothold", "clamp hit", "fall", "none"
  std::optional<double> first_t_s;
  std::string first_detail;
  bool fell_a{false}, fell_b{false};
  std::optional<double> t_fall_a, t_fall_b;
  std::string reason_a, reason_b;
  std::string error;                       ///< a replay that failed (nothing else is set)
};

/// Compares the traces of one paired episode from `from_s` on.
/// `from_a`, `from_b`: each side's first push. The same push fires at the same gait event, which
/// the two plants reach at different times, so each side is measured from its own push: steps
/// and footholds numbered from it, times taken after it, capture points relative to where each
/// was at it. Event times are reported on A's clock (A's push + the time after the push).
TriageResult TriagePair(const Trace& a, const Trace& b, const EpisodeDigest& da, const EpisodeDigest& db,
                        const std::optional<LimitsSpec>& limits_a, const std::optional<LimitsSpec>& limits_b, double from_a,
                        double from_b, const DiffThresholds& th);

struct Diff {
  CampaignAnalysis a, b;
  std::string plant_a, plant_b;
  std::vector<std::string> differences;  ///< allowed differences (plant, controller, limits)
  std::vector<std::int64_t> paired;
  DiffThresholds thresholds;
  std::vector<AgreementRow> rows;
  AgreementRow survival;                 ///< "fell" as a requirement (status not ok counts as a fall)
  std::int64_t disagreeing{0};           ///< episodes with any disagreeing requirement
  std::int64_t triage_limit{0};
  std::vector<TriageResult> triage;      ///< ascending index
};

/// Pairs and tabulates (no replay). Throws InputError for another scenario protocol or no
/// shared episode.
Diff MakeDiff(CampaignAnalysis a, CampaignAnalysis b);

/// The protocol of the scenarios: ProtocolOf without the plant.
nlohmann::json ScenarioProtocolOf(const StoredCampaign& campaign);

nlohmann::json DiffToJson(const Diff& d);
/// `traces`: for the first episode of each triage group, its two traces (may be absent).
struct DiffFigureTraces {
  std::int64_t index;
  Trace a, b;
};
class ReplayLinks;  // report/replay_page.h
/// `links`, when given: each triage group's episode links its two-plant replay page.
std::string DiffHtml(const Diff& d, const std::vector<DiffFigureTraces>& traces, ReplayLinks* links = nullptr,
                     const std::string& page_dir = ".");

struct DiffOptions {
  std::string a_db, b_db;
  std::string out_dir;  ///< empty: the current folder
  DiffThresholds thresholds;
  std::int64_t triage_limit{300};
  int threads{0};       ///< 0: all cores
  bool allow_incomplete{false};
};

/// Runs the command: writes diff.json and diff.html, prints the tables. Returns 0.
int RunDiff(const DiffOptions& options, const DiffTraceProvider& provider, std::ostream& out);

}  // namespace gaitproof
