#pragma once
/// Falsification (docs/search.md §3): search the campaign's own fault parameter box for a
/// scenario that violates a requirement, by minimising the requirement's robustness (the
/// verdict's worst margin over its characteristic scale, so that metres and dimensionless
/// margins share one search) with CMA-ES (pagmo 2) or, as the baseline to beat, uniform random
/// search; every candidate is an explicit scenario run through the one episode loop, in batches
/// on all cores, and kept in a results database of kind "falsify".
///
/// The decision vector: for every push fault, each of its occurrences' non-fixed parameters
/// (force components, or magnitude/impulse, direction and elevation; duration), for as many
/// occurrences as its trigger fires in an unpushed walk; for every other fault its non-fixed
/// values. Each coordinate is scaled to [0, 1] over its range. A choice distribution's values
/// are taken as the nearest choice. The start of each occurrence stays the campaign's (its
/// trigger); with `search_timing` each occurrence also gets a phase in [0, 1) of the step its
/// trigger fires in (beyond the campaign's own distribution: say so when reporting).
///
/// CMA-ES in pagmo 2.18 evaluates a generation one candidate at a time. To run a generation as
/// one parallel batch, each generation is first evolved on a copy of the algorithm (its state
/// and random engine copied) against a problem that only records the candidates; the batch is
/// run; the real algorithm then evolves against a problem that serves the batch's results. The
/// candidates of a generation are all drawn before any is evaluated, so both passes draw the
/// same ones. The initial population is a Latin hypercube of the population size.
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
#include "engine/scenario.h"

namespace gaitproof {

struct FalsifyOptions {
  std::string requirement;         ///< requirement id, e.g. "FALL-01"
  std::int64_t budget{200};        ///< episodes at most
  std::string optimizer{"cmaes"};  ///< "cmaes", "xnes" (pagmo 2) or "random"
  std::uint64_t seed{0};
  bool minimise_impulse{false};    ///< after the first falsifier, look for the one of smallest total impulse
  bool search_timing{false};
  AnalysisRun run;  ///< threads, out_dir, resume, stop, where batches run (analysis/run_options.h)
};

struct FalsifyResult {
  std::int64_t episodes{0};
  std::int64_t first_falsified{-1};      ///< episodes run up to and including the first falsifier; -1: none
  double best_robustness{std::numeric_limits<double>::infinity()};
  std::int64_t best_row{-1};
  Scenario best_scenario;
  double best_impulse_Ns{0.0};           ///< total impulse of the best (or smallest-impulse) falsifier
  std::int64_t smallest_impulse_row{-1};
  std::vector<double> best_so_far;       ///< best robustness after each episode
  std::size_t dimensions{0};
  std::int64_t resumed_episodes{0};      ///< served from the stored rows of a resumed search
  bool interrupted{false};               ///< stopped early (options.stop); falsify.json not written
  double wall_time_s{0.0};
  std::string db_path, json_path;
  nlohmann::json ToJson(const FalsifyOptions& o) const;
};

/// Minimises `objective` over [0, 1]^n with the CMA-ES batch wiring above (or uniform random):
/// `evaluate` gets a batch of points and returns their objective values. Stops when `stop`
/// says so or the budget is spent. For tests on analytic objectives and for RunFalsify.
/// Returns the number of evaluations.
std::int64_t MinimiseBatched(std::size_t n, std::int64_t budget, const std::string& optimizer, std::uint64_t seed,
                             const std::function<std::vector<double>(const std::vector<std::vector<double>>&)>& evaluate,
                             const std::function<bool()>& stop);

/// Runs the search into options.out_dir (results.db must not exist there). Throws InputError
/// for bad options (an unknown requirement id, a budget < 1, an unknown optimizer, a campaign
/// with no searchable parameter) before anything is written.
FalsifyResult RunFalsify(const Campaign& c, const FalsifyOptions& options);

/// Checks the options against the campaign without running anything (InputError naming the option).
void CheckFalsifyOptions(const Campaign& c, const FalsifyOptions& options);

/// The options that decide a falsification's path (stored in run_info "falsify_options").
nlohmann::json FalsifyOptionsJson(const FalsifyOptions& options);

}  // namespace gaitproof
