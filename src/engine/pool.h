#pragma once
/// Running episodes on all cores, apart from storing them.
///
/// An EpisodePool owns worker threads, each with its own EpisodeRunner (one plant, built once
/// per worker and reused across batches). `Run` hands the workers requests from a caller's
/// generator and passes their results back to the calling thread in batches, as they finish;
/// what the caller does with them (write them to a ResultStore, read the verdicts and choose
/// the next batch) is its own business. A search runs a batch, reads it, chooses the next; the
/// campaign runner streams a whole campaign through one call into the store.
///
/// Threading: `Run` and `RunBatch` are called from one thread at a time; the generator is
/// called under the pool's lock (it need not be thread-safe); the sink runs on the calling
/// thread. An episode is a pure function of its request, so the results do not depend on the
/// thread count; only their arrival order does (RunBatch restores request order).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/episode.h"
#include "engine/isolation.h"

namespace gaitproof {

class EpisodePool {
 public:
  /// `threads` <= 0: all cores. The campaign must outlive the pool. With isolation enabled,
  /// each worker runs its episodes in its own child process (engine/isolation.h), started here
  /// before any worker thread exists and restarted after a crash or a hard timeout.
  EpisodePool(const Campaign& campaign, int threads, IsolationOptions isolation = {});
  ~EpisodePool();
  EpisodePool(const EpisodePool&) = delete;
  EpisodePool& operator=(const EpisodePool&) = delete;

  /// Fills `*request` with the next request and returns true, or returns false when there are
  /// no more.
  using Generator = std::function<bool(EpisodeRequest* request)>;
  /// Receives finished results (completion order) on the calling thread, with, for each, the
  /// 0-based position in which the generator produced its request. May throw, which stops the
  /// workers taking requests and is rethrown once the episodes in flight are done.
  using Sink = std::function<void(std::vector<EpisodeResult>& results, const std::vector<std::int64_t>& order)>;

  struct Options {
    std::size_t batch_size{64};   ///< the sink is called at this many results ...
    double flush_s{0.5};          ///< ... or when this long has passed with at least one
    /// Set (e.g. by a signal handler) to stop taking requests; those in flight finish and
    /// reach the sink (isolated: within the isolation's stop grace, else they are killed and
    /// dropped).
    const std::atomic<bool>* stop{nullptr};
  };

  /// Runs requests until the generator is exhausted (or stop is set); returns how many ran.
  std::int64_t Run(const Generator& next, const Sink& sink, const Options& options);
  std::int64_t Run(const Generator& next, const Sink& sink) { return Run(next, sink, Options{}); }

  /// Runs `requests` and returns their results in request order.
  std::vector<EpisodeResult> RunBatch(const std::vector<EpisodeRequest>& requests);

  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  void WorkerLoop(std::size_t worker);

  const Campaign& campaign_;
  IsolationOptions isolation_;
  std::vector<std::unique_ptr<EpisodeProcess>> processes_;  // one per worker when isolated
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable work_cv_;   // workers wait for a job
  std::condition_variable done_cv_;   // the caller waits for results
  // The job in progress (guarded by mu_).
  const Generator* next_{nullptr};
  const std::atomic<bool>* stop_{nullptr};
  bool exhausted_{true};
  int busy_{0};
  std::int64_t taken_{0};                               // requests handed out in this Run
  std::deque<std::pair<std::int64_t, EpisodeResult>> results_;
  std::exception_ptr error_;
  bool shutdown_{false};
};

}  // namespace gaitproof
