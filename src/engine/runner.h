#pragma once
/// The campaign runner: episodes on all cores, results streamed into the store.
///
/// Workers take episode indices from a shared counter; each owns an EpisodeRunner (one plant).
/// Results go through a queue to the one thread that owns the ResultStore and writes them in
/// batches (one transaction per batch). Because an episode is a pure function of its index,
/// the stored rows (and `export`) are identical for any thread count, shard split, process
/// count, or interruption and resumption.
///
/// Resume: a run (killed, interrupted, or a shard retried by a scheduler) continues into its
/// database; only the indices absent from it run. A batch is one transaction, so a kill loses
/// at most the batch in flight, which then runs again; an index is never stored twice.
///
/// Shards: shard k of n (0 <= k < n) holds the indices i with i mod n == k (strided, so every
/// shard gets a similar mix of early and late indices and the same share of work).
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "engine/campaign.h"
#include "engine/provenance.h"
#include "engine/session.h"

namespace gaitproof {

/// Shard k of n; {0, 1} is the whole campaign.
struct ShardSpec {
  std::int64_t k{0};
  std::int64_t n{1};
  bool Contains(std::int64_t index) const { return index % n == k; }
  /// The number of the campaign's `episodes` in this shard.
  std::int64_t Size(std::int64_t episodes) const { return episodes > k ? (episodes - k + n - 1) / n : 0; }
  nlohmann::json ToJson() const { return {{"k", k}, {"n", n}}; }
  /// Parses "K/N"; throws InputError naming `what`.
  static ShardSpec Parse(const std::string& text, const std::string& what);
};

struct RunOptions {
  std::string db_path;          ///< results database to create (or to continue with resume)
  int threads{0};               ///< 0: all cores
  bool progress{true};          ///< progress on stderr
  std::string progress_label;   ///< prefix of progress lines (e.g. "rank 0/2: ")
  std::size_t batch_size{64};   ///< results per transaction
  bool resume{false};           ///< continue an existing database (or start one if absent)
  ShardSpec shard;
  /// Set (e.g. by a signal handler) to stop taking new episodes: those in flight finish and
  /// are committed, and RunCampaign returns with `interrupted`.
  const std::atomic<bool>* stop{nullptr};
  /// Runs every episode in a worker process (engine/isolation.h): a crash is that episode's row
  /// (status "crash", the signal in figures.error), an episode past HardTimeout(campaign) is
  /// killed (status "timeout"), and the run goes on. The rows are those of an in-process run.
  bool isolate{false};
  /// Runs only the absent indices below this (−1: all): a run taken forward in steps, each a
  /// prefix 0..index_limit−1 (certify --until-decided). Not for sweeps (InputError).
  std::int64_t index_limit{-1};
  /// Where batches of `batch_size` episodes run instead of one streaming pool, e.g. spread
  /// over the ranks of an MPI job (certify --until-decided under mpirun); `local` is this
  /// process's pool. The rows are the same; only the batching differs. Not with `isolate`.
  BatchExecutor executor;
  /// Merged into the manifest's provenance (e.g. the CLI's CLI11 and MPI versions).
  nlohmann::json extra_provenance = nlohmann::json::object();
};

struct RunSummary {
  std::int64_t episodes{0};     ///< episodes stored in the database (this run and before)
  std::int64_t expected{0};     ///< episodes of the shard (the whole campaign unless sharded)
  std::int64_t ran{0};          ///< episodes run by this call
  std::int64_t falls{0};        ///< over the stored episodes
  std::int64_t failures{0};     ///< stored episodes with status != ok
  std::int64_t timeouts{0};
  std::int64_t crashes{0};      ///< stored episodes with status "crash" (isolated runs only)
  bool complete{false};         ///< every episode of the shard is stored
  bool interrupted{false};      ///< stopped by options.stop before completion
  /// The fault coverage recorded at completion (see engine/faults.h), or null.
  nlohmann::json fault_coverage;
  double wall_time_s{0.0};
};


/// Runs the episodes of `campaign` (of options.shard) into options.db_path. Without resume the
/// database must not exist (InputError). With resume, an existing database must hold the same
/// config hash and shard (InputError naming both otherwise). At completion the database is
/// marked complete and its fault coverage recorded.
RunSummary RunCampaign(const Campaign& campaign, const RunOptions& options);

/// Progress on a stream: on a terminal, a live line (done/total, rate, ETA, falls); otherwise a
/// plain line at every 10 % step.
class Progress {
 public:
  Progress(std::int64_t total, std::int64_t already_done, bool enabled, std::FILE* out, bool tty,
           std::string label = {});
  /// `done` counts every stored episode (including those stored by earlier, interrupted runs).
  void Update(std::int64_t done, std::int64_t falls);

 private:
  std::int64_t total_, start_done_;
  bool enabled_, tty_;
  std::FILE* out_;
  std::string label_;
  double start_s_;
  double last_print_{-1.0};
  std::int64_t last_decile_;
};

}  // namespace gaitproof
