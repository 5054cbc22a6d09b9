#pragma once
/// The campaign runner: episodes on all cores, results streamed into the store.
///
/// Workers take episode indices from a shared counter; each owns an EpisodeRunner (one plant).
/// Results go through a queue to the one thread that owns the ResultStore and writes them in
/// batches (one transaction per batch). Because an episode is a pure function of its index,
/// the stored rows (and `export`) are identical for any thread count.
#include <cstdint>
#include <functional>
#include <string>

#include "engine/campaign.h"

namespace gaitproof {

struct RunOptions {
  std::string db_path;          ///< results database to create
  int threads{0};               ///< 0: all cores
  bool progress{true};          ///< progress on stderr
  std::size_t batch_size{64};   ///< results per transaction
};

struct RunSummary {
  std::int64_t episodes{0};
  std::int64_t falls{0};
  std::int64_t failures{0};     ///< episodes with status != ok
  double wall_time_s{0.0};
};

/// The provenance record of this build (code version, compiler, libraries, generator).
nlohmann::json BuildProvenance();

/// Runs every episode of `campaign` into a new database at options.db_path.
RunSummary RunCampaign(const Campaign& campaign, const RunOptions& options);

}  // namespace gaitproof
