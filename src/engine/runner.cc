#include "engine/runner.h"

#include <unistd.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <mutex>
#include <thread>


#include <filesystem>
#include <functional>

#include "core/error.h"
#include "engine/episode.h"
#include "engine/pool.h"
#include "engine/faults.h"
#include "engine/plants.h"
#include "engine/sweep.h"
#include "store/store.h"



namespace gaitproof {

ShardSpec ShardSpec::Parse(const std::string& text, const std::string& what) {
  const auto slash = text.find('/');
  auto bad = [&]() -> ShardSpec {
    throw InputError(what + " '" + text + "': expected K/N with 0 <= K < N (e.g. 0/4)");
  };
  if (slash == std::string::npos) return bad();
  try {
    std::size_t a = 0, b = 0;
    const std::string ks = text.substr(0, slash), ns = text.substr(slash + 1);
    ShardSpec s;
    s.k = std::stoll(ks, &a);
    s.n = std::stoll(ns, &b);
    if (a != ks.size() || b != ns.size() || s.n < 1 || s.k < 0 || s.k >= s.n) return bad();
    return s;
  } catch (const std::logic_error&) {
    return bad();
  }
}

namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Progress::Progress(std::int64_t total, std::int64_t already_done, bool enabled, std::FILE* out,
                   bool tty, std::string label)
    : total_(total), start_done_(already_done), enabled_(enabled), tty_(tty), out_(out),
      label_(std::move(label)), start_s_(SteadySeconds()),
      last_decile_(total > 0 ? (already_done * 10) / total : 10) {}

void Progress::Update(std::int64_t done, std::int64_t falls) {
  if (!enabled_) return;
  const double el = SteadySeconds() - start_s_;
  const double rate = el > 0 ? static_cast<double>(done - start_done_) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  if (tty_) {
    if (done != total_ && el - last_print_ < 0.2) return;
    last_print_ = el;
    std::fprintf(out_, "\r%s%lld/%lld episodes  %.1f/s  ETA %.0f s  falls %lld   ", label_.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total_), rate, eta,
                 static_cast<long long>(falls));
    if (done == total_) std::fputc('\n', out_);
  } else {
    const std::int64_t decile = total_ > 0 ? (done * 10) / total_ : 10;
    if (decile <= last_decile_) return;
    last_decile_ = decile;
    std::fprintf(out_, "%s%lld/%lld episodes (%lld%%), %.1f/s, ETA %.0f s, falls %lld\n", label_.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total_),
                 static_cast<long long>(decile * 10), rate, eta, static_cast<long long>(falls));
  }
  std::fflush(out_);
}

namespace {

/// Opens the database to continue, or creates it; checks that an existing one is this run's.
std::unique_ptr<ResultStore> OpenRunStore(const Campaign& campaign, const RunOptions& options) {
  Manifest m;
  m.campaign_name = campaign.name;
  m.config = ResolvedJson(campaign);
  m.config_hash = Sha256Hex(CanonicalJson(m.config));
  m.code_version = CodeVersion();
  m.provenance = BuildProvenance();
  m.provenance.update(options.extra_provenance);
  m.episodes = TotalEpisodes(campaign);
  m.seed = campaign.seed;
  m.created_utc = UtcNow();
  nlohmann::json info = nlohmann::json::object();
  if (options.shard.n > 1) info["shard"] = options.shard.ToJson();
  if (!options.resume || !std::filesystem::exists(options.db_path))
    return ResultStore::Create(options.db_path, m, info);

  auto store = ResultStore::Open(options.db_path, false);
  if (store->Kind() != "sampled")
    throw InputError(options.db_path + ": cannot resume: the database holds chosen episodes (kind '" + store->Kind() +
                     "'), not the sampled indices of a campaign");
  const Manifest old = store->ReadManifest();
  if (old.config_hash != m.config_hash)
    throw InputError(options.db_path + ": cannot resume: the database holds campaign '" + old.campaign_name +
                     "' with config hash " + old.config_hash + ", the campaign given now hashes to " +
                     m.config_hash + " (the campaign file, --episodes or --seed changed)");
  const auto old_shard = store->GetInfo("shard");
  const nlohmann::json want = options.shard.n > 1 ? options.shard.ToJson() : nlohmann::json(nullptr);
  const nlohmann::json have = old_shard ? *old_shard : nlohmann::json(nullptr);
  if (want != have)
    throw InputError(options.db_path + ": cannot resume: the database is " +
                     (have.is_null() ? std::string("the whole campaign") : "shard " + have.dump()) +
                     ", this run asks for " +
                     (want.is_null() ? std::string("the whole campaign") : "shard " + want.dump()));
  return store;
}

/// Hands the generator's requests to options.executor in batches of options.batch_size, each
/// batch's results to `sink` in request order, until the generator ends or a stop is asked for.
void RunInBatches(const Campaign& campaign, const EpisodePool::Generator& next, const RunOptions& options,
                  EpisodePool& pool, const std::function<void(std::vector<EpisodeResult>&)>& sink) {
  if (options.isolate) throw InputError(campaign.name + ": isolated episodes cannot run through a batch executor");
  const BatchRunner local = [&pool](const std::vector<EpisodeRequest>& q) { return pool.RunBatch(q); };
  const std::size_t size = std::max<std::size_t>(1, options.batch_size);
  bool more = true;
  while (more && !(options.stop && options.stop->load())) {
    std::vector<EpisodeRequest> batch;
    EpisodeRequest r;
    while (batch.size() < size && (more = next(&r))) batch.push_back(r);
    if (batch.empty()) break;
    std::vector<EpisodeResult> results = options.executor(campaign, batch, local);
    GP_CHECK(results.size() == batch.size(), "the batch executor returned " << results.size() << " results for "
                                                                             << batch.size() << " requests");
    sink(results);
  }
}

}  // namespace

RunSummary RunCampaign(const Campaign& campaign, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto store = OpenRunStore(campaign, options);
  auto stop_requested = [&] { return options.stop && options.stop->load(); };

  // A sweep runs its points one after the other, each the campaign's episodes 0..E-1 as rows
  // p·E + i of the one database (engine/sweep.h); a campaign without a sweep is one point.
  const std::int64_t total = TotalEpisodes(campaign);
  std::vector<SweepPoint> points;
  if (!campaign.sweep.empty()) points = SweepPoints(campaign, campaign.name);

  // The shard's rows not stored yet, ascending, handed out one at a time (a campaign of any
  // size needs no list of them).
  const std::vector<std::int64_t> have = store->Indices();
  const std::int64_t expected = options.shard.Size(total);
  if (options.index_limit >= 0 && !points.empty())
    throw InputError(campaign.name + ": a sweep cannot be run up to an index limit");
  const std::int64_t limit = options.index_limit >= 0 ? std::min(options.index_limit, total) : total;
  std::int64_t have_in_shard = 0;
  for (std::int64_t i : have)
    if (i >= 0 && i < limit && options.shard.Contains(i)) ++have_in_shard;
  const std::int64_t n_pending = options.shard.Size(limit) - have_in_shard;

  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  if (threads < 1) threads = 1;
  if (threads > n_pending) threads = static_cast<int>(std::max<std::int64_t>(n_pending, 1));

  RunSummary summary;
  summary.expected = expected;
  StoreTotals totals = store->Totals();
  Progress progress(expected, totals.episodes, options.progress, stderr, isatty(STDERR_FILENO) != 0,
                    options.progress_label);
  const std::int64_t n_points = points.empty() ? 1 : static_cast<std::int64_t>(points.size());
  std::size_t h = 0;
  for (std::int64_t p = 0; p < n_points && n_pending > 0 && !stop_requested(); ++p) {
    const std::int64_t lo = p * campaign.episodes, hi = std::min(lo + campaign.episodes, limit);
    std::int64_t cursor = lo + ((options.shard.k - lo % options.shard.n) % options.shard.n + options.shard.n) % options.shard.n;
    std::int64_t pending_here = 0;
    for (std::int64_t g = cursor; g < hi; g += options.shard.n) {
      while (h < have.size() && have[h] < g) ++h;
      if (!(h < have.size() && have[h] == g)) ++pending_here;
    }
    if (pending_here == 0) continue;
    std::size_t hp = 0;
    const EpisodePool::Generator next = [&](EpisodeRequest* r) {
      for (; cursor < hi; cursor += options.shard.n) {
        while (hp < have.size() && have[hp] < cursor) ++hp;
        if (hp < have.size() && have[hp] == cursor) continue;
        r->index = cursor - lo;  // the episode within the point: its random streams
        r->scenario.reset();
        r->origin = nullptr;
        cursor += options.shard.n;
        return true;
      }
      return false;
    };
    const Campaign& point_campaign = points.empty() ? campaign : points[static_cast<std::size_t>(p)].campaign;
    IsolationOptions isolation;
    isolation.enabled = options.isolate;
    isolation.hard_timeout_s = HardTimeout(point_campaign);
    EpisodePool pool(point_campaign, threads, isolation);
    const auto sink = [&](std::vector<EpisodeResult>& batch) {
      if (!points.empty())
        for (auto& r : batch) MarkSweepRow(campaign, points[static_cast<std::size_t>(p)], r.index, &r);
      store->Write(batch);
      for (const auto& r : batch) {
        ++summary.ran;
        ++totals.episodes;
        if (r.fell) ++totals.falls;
      }
      progress.Update(totals.episodes, totals.falls);
    };
    if (options.executor) {
      RunInBatches(point_campaign, next, options, pool, sink);
      continue;
    }
    EpisodePool::Options po;
    po.batch_size = options.batch_size;
    po.stop = options.stop;
    pool.Run(next, [&](std::vector<EpisodeResult>& batch, const std::vector<std::int64_t>&) { sink(batch); }, po);
  }


  totals = store->Totals();
  summary.episodes = totals.episodes;
  summary.falls = totals.falls;
  summary.failures = totals.not_ok;
  summary.timeouts = totals.timeouts;
  summary.crashes = totals.crashes;
  summary.complete = totals.episodes == expected;
  summary.interrupted = !summary.complete && stop_requested();
  if (summary.complete) {
    store->MarkComplete();
    summary.fault_coverage = RecordFaultCoverage(campaign, *store);
  }
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace gaitproof
