// The campaign engine's costs (src/engine, src/store): one episode against the store's cost of
// writing it, and the campaign runner at 1 and 2 threads (the speed-up). Memory at scale is
// measured outside this program, on the command line (see below).
//
//   ./bench_engine --benchmark_min_time=1
//
// Memory (flat in the number of episodes; resident set from /usr/bin/time -v), with the
// short-episode campaign campaigns/scale_lipm.yaml (0.5 s episodes, one push at 0.2 s):
//   /usr/bin/time -v gaitproof run campaigns/scale_lipm.yaml --out DIR --episodes N --threads 2 --quiet
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine/runner.h"
#include "store/store.h"

namespace gp = gaitproof;
namespace fs = std::filesystem;

namespace {

const gp::Campaign& Smoke() {
  static const gp::Campaign c = gp::LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  return c;
}

fs::path Scratch() {
  const auto dir = fs::temp_directory_path() / "gaitproof_bench_engine";
  fs::create_directories(dir);
  return dir;
}

/// One smoke episode (8 s simulated, LIPM + capture-step controller + monitors).
void BM_Episode(benchmark::State& state) {
  gp::EpisodeRunner runner(Smoke());
  std::int64_t i = 0;
  for (auto _ : state) {
    gp::EpisodeResult r = runner.Run(i++ % Smoke().episodes);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Episode)->Unit(benchmark::kMillisecond);

/// The store's cost per episode: batches of 64 real results written in one transaction each
/// (what the runner's writer thread does), WAL journal, synchronous=NORMAL.
void BM_StoreWritePerEpisode(benchmark::State& state) {
  gp::EpisodeRunner runner(Smoke());
  std::vector<gp::EpisodeResult> sample;
  for (std::int64_t i = 0; i < 64; ++i) sample.push_back(runner.Run(i % Smoke().episodes));
  const std::string path = (Scratch() / "store_bench.db").string();
  fs::remove(path);
  gp::Manifest m;
  m.campaign_name = "bench";
  m.config_hash = "bench";
  m.episodes = 1 << 30;
  auto store = gp::ResultStore::Create(path, m);
  std::int64_t next = 0;
  for (auto _ : state) {
    for (auto& r : sample) r.index = next++;
    store->Write(sample);
  }
  state.SetItemsProcessed(state.iterations() * 64);
  state.counters["us_per_episode"] = benchmark::Counter(
      static_cast<double>(state.iterations() * 64), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  store.reset();
  fs::remove(path);
  fs::remove(path + "-wal");
  fs::remove(path + "-shm");
}
BENCHMARK(BM_StoreWritePerEpisode)->Unit(benchmark::kMillisecond);

/// The whole runner on 48 smoke episodes with 1 and 2 worker threads (wall time: the speed-up
/// is the ratio of the two).
void BM_Campaign(benchmark::State& state) {
  gp::Campaign c = Smoke();
  c.episodes = 48;
  const std::string path = (Scratch() / "campaign_bench.db").string();
  for (auto _ : state) {
    fs::remove(path);
    gp::RunOptions o;
    o.db_path = path;
    o.threads = static_cast<int>(state.range(0));
    o.progress = false;
    const gp::RunSummary s = gp::RunCampaign(c, o);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * c.episodes);
  fs::remove(path);
}
BENCHMARK(BM_Campaign)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
