#pragma once
/// Rare-event estimation (docs/estimate.md): the probability that a requirement fails in one
/// episode under the campaign's own fault distributions, by subset simulation or nonparametric
/// adaptive importance sampling (OpenTURNS 1.20's SubsetSampling and NAIS), or by plain Monte
/// Carlo through the same path (the reference the other two are checked against).
///
/// The random input: every random value the campaign's faults draw per episode, one coordinate
/// per push occurrence and parameter (as a search's dimensions, analysis/dimensions.h), for as
/// many occurrences as each push's trigger fires in an unpushed walk. Its distribution is the
/// product of the campaign's marginals (uniform, normal, truncated normal), built as OpenTURNS
/// distributions; the algorithms work in the standard normal space of OpenTURNS'
/// iso-probabilistic transformation, and each point is mapped back to the fault values and run
/// as an explicit scenario (every one stored, replayable). The plant's own noise (IMU noise,
/// per-episode biases) is not a coordinate: each evaluation gets a fresh noise key (campaign
/// seed, evaluation number), i.e. the noise is drawn from its own distribution independently of
/// the point, which every method here allows (for subset simulation it is an independence
/// proposal for those coordinates, always accepted).
///
/// The limit state is the requirement's robustness: the verdict's worst margin over its
/// characteristic scale, forced below zero when the verdict fails; "any" is the union of every
/// requirement's failure, whose limit state is the minimum of theirs (one scalar, so no union
/// event is built). Failure: limit state < 0.
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/run_options.h"
#include "analysis/dimensions.h"
#include "engine/campaign.h"

namespace gaitproof {

/// The algorithm's settings (independent of campaigns: tests run them on analytic limit states).
struct RareEventSettings {
  std::string method{"subset"};   ///< "subset", "nais" or "mc"
  std::int64_t budget{10000};     ///< evaluations at most
  std::uint64_t seed{0};
  std::int64_t per_level{1000};   ///< subset: samples per level; nais: per iteration; mc: batch size
  double p0{0.1};                 ///< subset: conditional probability per level; nais: quantile level
  double confidence{0.95};        ///< two-sided level of the interval
  /// subset, for tests of the OpenTURNS defect worked around (rare_event.cc): points per block;
  /// 0 = p0·N, one step of every chain (the only correct value).
  std::int64_t subset_block{0};
};

struct RareEventEstimate {
  std::string method;
  double probability{0.0};
  double cov{std::numeric_limits<double>::quiet_NaN()};  ///< coefficient of variation as the method estimates it
  /// subset: Au and Beck's CoV for fully correlated levels (the interval's); NaN otherwise
  double cov_upper{std::numeric_limits<double>::quiet_NaN()};
  double lo{0.0}, hi{1.0};        ///< the interval at `confidence`
  double confidence{0.95};
  std::string interval;           ///< how the interval is defined (method-specific, stated)
  double ess{0.0};                ///< effective sample size (defined per method in docs/estimate.md)
  std::int64_t evaluations{0};
  std::int64_t failures{0};       ///< evaluated points in the failure domain
  /// Plain-MC episodes with the same coefficient of variation: (1 - p) / (p cov²).
  double mc_equivalent{std::numeric_limits<double>::quiet_NaN()};
  /// Subset simulation: plain MC's episodes for the interval's CoV (fully correlated levels),
  /// the conservative end of what the estimate is worth; NaN for the other methods.
  double mc_equivalent_correlated{std::numeric_limits<double>::quiet_NaN()};
  bool converged{true};           ///< false: the budget ran out first (the estimate is then not one)
  std::string note;               ///< what happened when not converged, or a workaround applied
  std::vector<double> level_thresholds;     ///< subset / nais: the intermediate thresholds
  std::vector<double> level_probabilities;  ///< subset: conditional probability per level
  std::vector<double> level_gamma;          ///< subset: chain-correlation factor per level
  nlohmann::json ToJson() const;
};

/// Refuses (InputError naming the option) a bad method, budget, level size, p0 or confidence.
void CheckRareEventSettings(const RareEventSettings& s);

/// Standard normal points (one per row, n coordinates) in, limit-state values out.
using BatchLimitState = std::function<std::vector<double>(const std::vector<std::vector<double>>& points)>;

/// Estimates P(g(U) < 0), U standard normal in R^n, with `s.method`; `g` is called with whole
/// batches (a level of subset simulation, an iteration of NAIS, a block of MC). Deterministic
/// for a seed. Throws InputError for a bad method, budget or level setting; a limit state that
/// throws propagates (the estimate stops). When `stop` returns true after a batch, evaluation
/// stops and the result is marked not converged.
RareEventEstimate EstimateInStandardSpace(std::size_t n, const RareEventSettings& s, const BatchLimitState& g,
                                          const std::function<bool()>& stop = {});

/// A requirement's robustness in one episode, the limit state above: the verdict's worst margin
/// over its characteristic scale, at most -1e-12 when the verdict failed and at least 0 when it
/// passed (±1e300 for a verdict without a finite margin), NaN when the episode has no verdict for
/// `id`. The union "any" is the minimum over the requirements.
double RequirementRobustness(const EpisodeResult& r, const std::string& id);
/// Refuses (InputError "COMMAND: --requirement: ...", listing the ids) a requirement the
/// campaign does not have; "any" is the union of all.
void CheckRequirementOrAny(const Campaign& c, const std::string& requirement, const std::string& command);
/// The union's robustness so far `a` with one more requirement's `b`: the minimum, NaN (failed)
/// when either is NaN (a missing verdict fails the union too).
double UnionRobustness(double a, double b);

struct EstimateOptions {
  std::string requirement;        ///< a requirement id, or "any"
  RareEventSettings settings;
  AnalysisRun run;  ///< threads, out_dir, resume, stop, where batches run (analysis/run_options.h)
};

struct EstimateResult {
  RareEventEstimate estimate;
  std::vector<SearchDimension> dims;
  std::vector<std::int64_t> failure_rows;   ///< rows of episodes in the failure domain
  double wall_time_s{0.0};
  bool interrupted{false};
  std::int64_t stored{0};            ///< rows in results.db at the end (also when interrupted)
  std::int64_t resumed_episodes{0};  ///< served from the stored rows of a resumed estimate
  std::string db_path, json_path;
};

/// Checks the options against the campaign (InputError naming the option or the fault) without
/// running anything.
void CheckEstimateOptions(const Campaign& c, const EstimateOptions& o);

/// Runs the estimate into options.out_dir (results.db, estimate.json).
EstimateResult RunEstimate(const Campaign& c, const EstimateOptions& options);

}  // namespace gaitproof
