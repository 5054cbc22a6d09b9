// The cost of running episodes in worker processes (run --isolate, engine/isolation.h): the
// same requests through one pool worker in-process and isolated, on the LIPM paper protocol
// and on the GTX-III. The cost per episode is the difference of the two, read in one run:
//
//   ./bench_isolation --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "engine/campaign.h"
#include "engine/plants.h"
#include "engine/pool.h"

namespace gp = gaitproof;

namespace {

const gp::Campaign& Load(const std::string& file) {
  static std::vector<std::pair<std::string, gp::Campaign>> cache;
  for (const auto& [f, c] : cache)
    if (f == file) return c;
  cache.emplace_back(file, gp::LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/" + file));
  return cache.back().second;
}

/// Episodes of `file` through a one-worker pool, `batch` per iteration; arg 0 in-process, 1
/// isolated.
void PoolEpisodes(benchmark::State& state, const std::string& file, std::int64_t batch) {
  const gp::Campaign& c = Load(file);
  gp::IsolationOptions iso;
  iso.enabled = state.range(0) == 1;
  gp::EpisodePool pool(c, 1, iso);
  std::int64_t next = 0;
  for (auto _ : state) {
    std::vector<gp::EpisodeRequest> requests(static_cast<std::size_t>(batch));
    for (auto& r : requests) r.index = next++ % c.episodes;
    auto results = pool.RunBatch(requests);
    benchmark::DoNotOptimize(results);
  }
  state.SetItemsProcessed(state.iterations() * batch);
  // Wall seconds per episode (printed with an SI prefix: 12.3m = 12.3 ms).
  state.counters["s_per_episode"] = benchmark::Counter(
      static_cast<double>(state.iterations() * batch), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(iso.enabled ? "isolated" : "in-process");
}

void BM_LipmPaper(benchmark::State& state) { PoolEpisodes(state, "paper_lipm.yaml", 32); }
BENCHMARK(BM_LipmPaper)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Gtx3Paper(benchmark::State& state) {
  try {
    (void)gp::MakePlant(Load("paper_gtx3.yaml"));
  } catch (const gp::InputError& e) {
    state.SkipWithError(e.what());  // a build without the multibody plant
    return;
  }
  PoolEpisodes(state, "paper_gtx3.yaml", 2);
}
BENCHMARK(BM_Gtx3Paper)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
