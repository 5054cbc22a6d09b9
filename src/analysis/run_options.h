#pragma once
/// How an analysis (envelope, falsify, estimate, sensitivity) runs, the same for all of them:
/// its threads, its output folder and database, resume, stopping and where its batches run.
/// Each analysis's options hold one (`run`); the command line fills it from the same flags
/// (--threads, --out, --resume, --quiet) for every analysis command.
#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/session.h"

namespace gaitproof {

struct AnalysisRun {
  int threads{0};        ///< worker threads; 0: all cores
  bool progress{true};   ///< progress lines on stderr
  /// The output folder: results.db (every episode, replayable) and the analysis's own files.
  std::string out_dir;
  /// Continue the analysis stored in out_dir/results.db (start it when absent): it walks its
  /// path again, serving the stored rows instead of running them, so the output equals an
  /// uninterrupted run's and no row is written twice. The options must be those it was
  /// started with (InputError otherwise; threads may differ).
  bool resume{false};
  /// Checked after every batch: when set (e.g. by a signal handler), the analysis stops with
  /// what it has stored and its result's `interrupted` set; nothing else is written.
  const std::atomic<bool>* stop{nullptr};
  /// Stop the same way once at least this many episodes are stored (0: never): a cut at a
  /// chosen point, for tests of resume.
  std::int64_t stop_after_episodes{0};
  /// Where batches of chosen scenarios run (ScenarioSessionOptions::executor): e.g. over the
  /// ranks of an MPI job. Absent: this process's pool.
  BatchExecutor executor;
};

/// The session of an analysis's chosen episodes: the database `db_path` of kind `kind` with
/// run_info `info` (continued with run.resume), batches on run.threads or run.executor.
inline ScenarioSessionOptions SessionOptionsFor(const AnalysisRun& run, const std::string& db_path,
                                                const std::string& kind, const nlohmann::json& info) {
  ScenarioSessionOptions so;
  so.threads = run.threads;
  so.db_path = db_path;
  so.kind = kind;
  so.resume = run.resume;
  so.info = info;
  so.executor = run.executor;
  return so;
}

/// True when the analysis stops after its current batch (with `stored` episodes stored): the
/// stop flag is set, or run.stop_after_episodes are stored.
inline bool StopRequested(const AnalysisRun& run, std::int64_t stored) {
  return (run.stop && run.stop->load()) || (run.stop_after_episodes > 0 && stored >= run.stop_after_episodes);
}

}  // namespace gaitproof
