#pragma once
/// The page of a sweep (sweep.html, sweep.json): per point of the grid (engine/sweep.h), the
/// survival and each requirement's failure rate with two-sided Clopper-Pearson intervals, drawn
/// against each axis; and per point the paired comparison with the reference point, episode by
/// episode (the points ran the same scenarios): the discordant pairs and McNemar's exact test.
///
/// The reference point is the one whose every value is the campaign's own value at the axis's
/// first path (a scaled axis: factor 1); when the grid has no such point, the first point.
/// Rows are read as the engine writes them: row g is episode g mod E of point g div E, E the
/// campaign's `episodes`.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "report/analysis.h"
#include "stats/stats.h"

namespace gaitproof {

struct SweepAxisInfo {
  std::string name;
  std::vector<std::string> paths;
  std::vector<double> values;
  bool scale{false};
};

/// One rate at one point: k of n, with its interval, and the pairing with the reference point.
struct SweepRate {
  std::int64_t k{0};
  std::int64_t n{0};
  stats::ProbabilityInterval interval;
  std::int64_t pairs{0};                 ///< episodes present at both points
  std::int64_t worse{0};                 ///< fail here, pass at the reference (McNemar's b)
  std::int64_t better{0};                ///< pass here, fail at the reference (c)
  double p_two_sided{1.0};               ///< McNemar exact
};

struct SweepPointResult {
  std::int64_t point{0};
  std::vector<double> values;            ///< one per axis
  SweepRate falls;                       ///< episodes that did not survive (fell or not ok)
  std::vector<SweepRate> requirements;   ///< parallel to CampaignAnalysis::requirements
};

struct SweepAnalysis {
  std::string campaign;
  std::vector<SweepAxisInfo> axes;
  std::int64_t episodes_per_point{0};
  double confidence{0.95};
  std::int64_t reference_point{0};
  bool reference_is_campaign{false};     ///< the reference holds the campaign's own values
  std::vector<std::string> requirement_ids;
  std::vector<SweepPointResult> points;
};

/// The sweep of the analysed database, or nullopt when its campaign has no sweep.
std::optional<SweepAnalysis> AnalyzeSweep(const CampaignAnalysis& a);
nlohmann::json SweepJson(const SweepAnalysis& s);
std::string SweepHtml(const SweepAnalysis& s);
/// Throws InputError when `a` is a sweep's database: `command` (certify, compare, diff, history,
/// a baseline) judges one campaign, and pooling the points would judge none of them.
void RefuseSweep(const CampaignAnalysis& a, const std::string& command);
/// Writes `dir`/sweep.json and `dir`/sweep.html for a sweep's database; returns the page's
/// path, or an empty string when the campaign has no sweep.
std::string WriteSweepReport(const CampaignAnalysis& a, const std::string& dir);

}  // namespace gaitproof
