#include "engine/pool.h"

#include <algorithm>
#include <chrono>

namespace gaitproof {

EpisodePool::EpisodePool(const Campaign& campaign, int threads, IsolationOptions isolation)
    : campaign_(campaign), isolation_(isolation) {
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  if (n < 1) n = 1;
  if (isolation_.enabled) {
    // Children are forked here, while this pool has no thread of its own yet.
    for (int i = 0; i < n; ++i) {
      processes_.push_back(std::make_unique<EpisodeProcess>(campaign_, isolation_));
      processes_.back()->Start();
    }
  }
  for (int i = 0; i < n; ++i)
    workers_.emplace_back([this, i] { WorkerLoop(static_cast<std::size_t>(i)); });
}

EpisodePool::~EpisodePool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    shutdown_ = true;
  }
  work_cv_.notify_all();
  for (auto& t : workers_) t.join();
}

void EpisodePool::WorkerLoop(std::size_t worker) {
  // The plant is built on first use, in this thread (or in this worker's child process), and
  // kept for every later job.
  std::unique_ptr<EpisodeRunner> runner;
  EpisodeProcess* process = isolation_.enabled ? processes_[worker].get() : nullptr;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    work_cv_.wait(lock, [&] { return shutdown_ || (!exhausted_ && next_ != nullptr); });
    if (shutdown_) return;
    EpisodeRequest request;
    if (!(*next_)(&request)) {
      exhausted_ = true;
      done_cv_.notify_all();
      continue;
    }
    ++busy_;
    const std::int64_t seq = taken_++;
    const std::atomic<bool>* stop = stop_;
    lock.unlock();
    try {
      if (process) {
        std::optional<EpisodeResult> r = process->Run(request, stop);
        lock.lock();
        if (r) results_.emplace_back(seq, std::move(*r));
      } else {
        if (!runner) runner = std::make_unique<EpisodeRunner>(campaign_);
        EpisodeResult r = runner->Run(request);
        lock.lock();
        results_.emplace_back(seq, std::move(r));
      }
    } catch (...) {
      lock.lock();
      if (!error_) error_ = std::current_exception();
      exhausted_ = true;  // stop the others
    }
    --busy_;
    done_cv_.notify_all();
  }
}

std::int64_t EpisodePool::Run(const Generator& next, const Sink& sink, const Options& options) {
  auto stop_requested = [&] { return options.stop && options.stop->load(); };
  // The generator the workers call; it also honours the stop flag.
  const Generator gated = [&](EpisodeRequest* r) { return !stop_requested() && next(r); };
  std::int64_t ran = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    next_ = &gated;
    stop_ = options.stop;
    exhausted_ = false;
    taken_ = 0;
    error_ = nullptr;
    results_.clear();
  }
  work_cv_.notify_all();

  std::exception_ptr sink_error;
  std::vector<EpisodeResult> batch;
  std::vector<std::int64_t> order;
  for (;;) {
    bool finished = false;
    {
      std::unique_lock<std::mutex> lock(mu_);
      done_cv_.wait_for(lock, std::chrono::duration<double>(options.flush_s), [&] {
        return results_.size() >= options.batch_size || (exhausted_ && busy_ == 0);
      });
      while (!results_.empty()) {
        order.push_back(results_.front().first);
        batch.push_back(std::move(results_.front().second));
        results_.pop_front();
      }
      finished = exhausted_ && busy_ == 0;
    }
    if (!batch.empty()) {
      ran += static_cast<std::int64_t>(batch.size());
      if (!sink_error) {
        try {
          sink(batch, order);
        } catch (...) {
          sink_error = std::current_exception();
          std::lock_guard<std::mutex> lock(mu_);
          exhausted_ = true;
        }
      }
      batch.clear();
      order.clear();
    }
    if (finished) break;
  }
  std::exception_ptr worker_error;
  {
    std::lock_guard<std::mutex> lock(mu_);
    next_ = nullptr;
    stop_ = nullptr;
    worker_error = error_;
    error_ = nullptr;
  }
  if (sink_error) std::rethrow_exception(sink_error);
  if (worker_error) std::rethrow_exception(worker_error);
  return ran;
}

std::vector<EpisodeResult> EpisodePool::RunBatch(const std::vector<EpisodeRequest>& requests) {
  std::size_t j = 0;
  std::vector<EpisodeResult> out(requests.size());
  const Generator next = [&](EpisodeRequest* r) {
    if (j >= requests.size()) return false;
    *r = requests[j++];
    return true;
  };
  Run(next, [&](std::vector<EpisodeResult>& done, const std::vector<std::int64_t>& order) {
    for (std::size_t k = 0; k < done.size(); ++k) out[static_cast<std::size_t>(order[k])] = std::move(done[k]);
  });
  return out;
}

}  // namespace gaitproof
