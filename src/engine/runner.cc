#include "engine/runner.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <mutex>
#include <thread>

#include <Eigen/Core>
#include <sundials/sundials_config.h>
#include <yaml-cpp/yaml.h>

#include "engine/episode.h"
#include "store/store.h"

#ifndef GAITPROOF_GIT_DESCRIBE
#define GAITPROOF_GIT_DESCRIBE "unknown"
#endif
#ifndef GAITPROOF_CXX_FLAGS
#define GAITPROOF_CXX_FLAGS ""
#endif

namespace gaitproof {

nlohmann::json BuildProvenance() {
  nlohmann::json p;
  p["code_version"] = GAITPROOF_GIT_DESCRIBE;
  p["compiler"] = std::string("g++ ") + __VERSION__;
  p["cxx_flags"] = GAITPROOF_CXX_FLAGS;
  p["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
               "." + std::to_string(EIGEN_MINOR_VERSION);
  p["sundials"] = SUNDIALS_VERSION;
  p["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                       std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                       std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  p["random_generator"] = "Random123 Philox4x64-10, key (seed, episode), counter (n, purpose hash)";
  return p;
}

namespace {

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

/// Progress on stderr: a live line on a terminal, a plain line every 10 % otherwise.
class Progress {
 public:
  Progress(std::int64_t total, bool enabled)
      : total_(total), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void Update(std::int64_t done, std::int64_t falls) {
    if (!enabled_) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    if (tty_) {
      if (done != total_ && el - last_print_ < 0.2) return;
      last_print_ = el;
      std::fprintf(stderr, "\r%lld/%lld episodes  %.1f/s  ETA %.0f s  falls %lld   ",
                   static_cast<long long>(done), static_cast<long long>(total_), rate, eta,
                   static_cast<long long>(falls));
      if (done == total_) std::fputc('\n', stderr);
    } else {
      const std::int64_t decile = total_ > 0 ? (done * 10) / total_ : 10;
      if (decile <= last_decile_) return;
      last_decile_ = decile;
      std::fprintf(stderr, "%lld/%lld episodes (%lld%%), %.1f/s, ETA %.0f s, falls %lld\n",
                   static_cast<long long>(done), static_cast<long long>(total_),
                   static_cast<long long>(decile * 10), rate, eta, static_cast<long long>(falls));
    }
  }

 private:
  std::int64_t total_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_;
  double last_print_{-1.0};
  std::int64_t last_decile_{0};
};

}  // namespace

RunSummary RunCampaign(const Campaign& campaign, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Manifest m;
  m.campaign_name = campaign.name;
  m.config = ResolvedJson(campaign);
  m.config_hash = Sha256Hex(CanonicalJson(m.config));
  m.code_version = GAITPROOF_GIT_DESCRIBE;
  m.provenance = BuildProvenance();
  m.episodes = campaign.episodes;
  m.seed = campaign.seed;
  m.created_utc = UtcNow();
  auto store = ResultStore::Create(options.db_path, m);

  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  if (threads < 1) threads = 1;
  if (threads > campaign.episodes) threads = static_cast<int>(campaign.episodes);

  std::atomic<std::int64_t> next{0};
  std::mutex mu;
  std::condition_variable cv;
  std::deque<EpisodeResult> queue;
  int workers_left = threads;
  std::exception_ptr worker_error;

  auto worker = [&]() {
    try {
      EpisodeRunner runner(campaign);
      for (;;) {
        const std::int64_t i = next.fetch_add(1);
        if (i >= campaign.episodes) break;
        EpisodeResult r = runner.Run(i);
        std::lock_guard<std::mutex> lock(mu);
        queue.push_back(std::move(r));
        cv.notify_one();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!worker_error) worker_error = std::current_exception();
      next.store(campaign.episodes);  // stop the others
    }
    std::lock_guard<std::mutex> lock(mu);
    --workers_left;
    cv.notify_one();
  };

  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);

  RunSummary summary;
  Progress progress(campaign.episodes, options.progress);
  std::vector<EpisodeResult> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(500),
                  [&] { return queue.size() >= options.batch_size || workers_left == 0; });
      while (!queue.empty()) {
        batch.push_back(std::move(queue.front()));
        queue.pop_front();
      }
    }
    if (!batch.empty()) {
      try {
        store->Write(batch);
      } catch (...) {
        next.store(campaign.episodes);
        for (auto& th : pool) th.join();
        throw;
      }
      for (const auto& r : batch) {
        ++summary.episodes;
        if (r.fell) ++summary.falls;
        if (r.status != "ok") ++summary.failures;
      }
      batch.clear();
      progress.Update(summary.episodes, summary.falls);
    }
    std::lock_guard<std::mutex> lock(mu);
    if (workers_left == 0 && queue.empty()) break;
  }
  for (auto& th : pool) th.join();
  if (worker_error) std::rethrow_exception(worker_error);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace gaitproof
