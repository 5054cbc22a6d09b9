#pragma once
/// Global sensitivity analysis (docs/sensitivity.md): Sobol' first-order and total indices of an
/// episode's outcome with respect to a campaign's sweep axes and the episode's own draws, by
/// OpenTURNS 1.20's pick-freeze design (SobolIndicesExperiment) and estimators (Saltelli,
/// Jansen, Martinez, Mauntz-Kucherenko), with bootstrap intervals.
///
/// The inputs: each sweep axis read as a continuous uniform range [min(values), max(values)]
/// (its grid of values only gives the range), plus one more input, "episode draws": the
/// episode's own randomness (the campaign's fault draws and the plant's noise), as an episode
/// index whose random streams (campaign seed, index) give its pushes. The design is drawn over
/// d + 1 independent Uniform(0, 1) coordinates; an axis maps affinely to its range, the last
/// coordinate u to the index floor(u·2^31). The pick-freeze matrices keep or swap that column
/// like any other, so an episode index is frozen or redrawn exactly as an axis value is: the
/// estimators hold for it, and its own indices say how much of the outcome's variance the
/// pushes carry.
///
/// The outputs per episode: the failure indicator (the requirement failed, or for "any" any
/// requirement failed, or a verdict is missing) and the worst margin, the requirement's
/// robustness (analysis/estimate.h RequirementRobustness; for "any" the minimum over the
/// requirements, the estimate's union limit state).
#include <atomic>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/run_options.h"
#include "engine/campaign.h"

namespace gaitproof {

/// The estimator's settings (independent of campaigns: tests run them on analytic functions).
struct SobolSettings {
  std::string estimator{"saltelli"};  ///< saltelli, jansen, martinez or mauntz
  std::int64_t size{1000};            ///< N, the base sample size: (n + 2)·N evaluations
  std::uint64_t seed{0};
  std::int64_t bootstrap{200};        ///< bootstrap resamples of the interval
  double confidence{0.95};            ///< two-sided level of each index's interval
};

/// Refuses (InputError naming the option) a bad estimator, size, bootstrap size or level.
void CheckSobolSettings(const SobolSettings& s);

/// The pick-freeze design over n independent Uniform(0, 1) inputs: (n + 2)·N rows of n
/// coordinates, OpenTURNS' order (A, B, then E_1 .. E_n, E_i = A with column i from B).
/// Deterministic for a seed.
std::vector<std::vector<double>> SobolDesign(std::size_t n, const SobolSettings& s);

struct SobolIndex {
  double first{std::numeric_limits<double>::quiet_NaN()};
  double first_lo{std::numeric_limits<double>::quiet_NaN()}, first_hi{std::numeric_limits<double>::quiet_NaN()};
  double total{std::numeric_limits<double>::quiet_NaN()};
  double total_lo{std::numeric_limits<double>::quiet_NaN()}, total_hi{std::numeric_limits<double>::quiet_NaN()};
};

struct SobolOutput {
  std::string name;
  bool defined{false};           ///< false: the output is constant (or not finite) over the design
  std::string note;              ///< why not defined
  double mean{0.0}, variance{0.0};
  std::vector<SobolIndex> inputs;  ///< one per input, design order
  nlohmann::json ToJson(const std::vector<std::string>& input_names) const;
};

/// The indices of one output `y` (one value per design row) over `design` (SobolDesign's, n
/// inputs, N = s.size; its values are not used by the estimators, only its shape). Intervals: OpenTURNS' bootstrap (s.bootstrap resamples of the N base
/// rows, each index's interval the [(1-c)/2, (1+c)/2] quantiles of a kernel-smoothed fit of its
/// bootstrap sample).
SobolOutput SobolIndices(const std::vector<std::vector<double>>& design, const std::vector<double>& y,
                         const SobolSettings& s, const std::string& name);

/// How SobolIndices defines the interval (stated in sensitivity.json).
std::string SobolIntervalDefinition(const SobolSettings& s);

struct SensitivityOptions {
  std::string requirement{"any"};  ///< a requirement id, or "any"
  SobolSettings settings;
  /// threads, out_dir, resume, stop (analysis/run_options.h); its episodes run at their own
  /// points of the sweep axes, on its own threads: an executor is refused.
  AnalysisRun run;
};

struct SensitivityResult {
  std::vector<std::string> inputs;  ///< axis names, then "episode draws"
  std::vector<SobolOutput> outputs;  ///< failure, worst margin
  std::int64_t episodes{0};
  std::int64_t resumed_episodes{0};  ///< served from the stored rows of a resumed study
  std::int64_t failures{0};
  double wall_time_s{0.0};
  bool interrupted{false};
  std::string db_path, json_path;
  nlohmann::json json;
};

/// The input name of the episode's own draws.
extern const char* const kEpisodeDrawsInput;

/// Checks the options against the campaign (InputError naming the option or the key) without
/// running anything: the campaign has sweep axes, each with two distinct values at least, and
/// is valid at every corner of the box of ranges.
void CheckSensitivityOptions(const Campaign& c, const SensitivityOptions& o);

/// Runs the design into options.out_dir (results.db, sensitivity.json): row k of the database
/// is design row k, its origin {"kind": "sensitivity", "row", "episode", "axis_values": [...],
/// "values": {axis: value}}, from which `gaitproof replay` rebuilds the row's campaign
/// (CampaignAt) and reruns its stored scenario.
SensitivityResult RunSensitivity(const Campaign& c, const SensitivityOptions& options);

}  // namespace gaitproof
