// Whole-episode and whole-campaign speed of the paper's protocol on the LIPM.
//
//   ./build/tests/bench/bench_campaign --benchmark_counters_tabular=true
//
// BM_PaperEpisode/<integrator>: one 20 s paper-protocol episode (2,500 ticks of 8 ms) with the
//   capture-step controller and the four monitors, per core.
// BM_PaperEpisodeExplicit/1: the same episodes (closed form) run from their recorded scenarios.
// BM_PaperCampaign/<integrator>/<threads>: a campaign of 200 episodes written to SQLite, wall
//   time; "episodes_per_s" extrapolates to the 10,000-episode target (60 s on 2 cores).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "engine/campaign.h"
#include "plants/lipm/lipm_plant.h"
#include "engine/episode.h"
#include "engine/runner.h"
#include "engine/scenario.h"
#include "store/record_codec.h"

namespace gp = gaitproof;

namespace {

gp::Campaign Paper(const std::string& integrator) {
  gp::Campaign c = gp::LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/paper_lipm.yaml");
  c.plant_options.Get<gaitproof::LipmOptions>("lipm").integrator = integrator;
  return c;
}

const char* IntegratorName(int64_t i) { return i == 0 ? "cvode" : "closed_form"; }

void BM_PaperEpisode(benchmark::State& state) {
  const gp::Campaign c = Paper(IntegratorName(state.range(0)));
  gp::EpisodeRunner runner(c);
  std::int64_t index = 0, ticks = 0, falls = 0;
  for (auto _ : state) {
    const gp::EpisodeResult r = runner.Run(index++);
    ticks += static_cast<std::int64_t>(r.sim_time_s / c.controller.period_s + 0.5);
    falls += r.fell ? 1 : 0;
    benchmark::DoNotOptimize(r.steps);
  }
  state.SetLabel(IntegratorName(state.range(0)));
  state.counters["us_per_tick"] = benchmark::Counter(
      static_cast<double>(ticks), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
  state.counters["fall_rate"] = static_cast<double>(falls) / static_cast<double>(index);
}
BENCHMARK(BM_PaperEpisode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same episodes as BM_PaperEpisode, each run from the explicit scenario its sampled run
// recorded (the realised scenario read back as a row would be): the cost of serving chosen
// values through the scenario seam instead of drawing them.
void BM_PaperEpisodeExplicit(benchmark::State& state) {
  const gp::Campaign c = Paper(IntegratorName(state.range(0)));
  gp::EpisodeRunner runner(c);
  std::vector<gp::EpisodeRequest> requests;
  for (std::int64_t i = 0; i < 64; ++i) {
    const gp::EpisodeResult r = runner.Run(i);
    gp::EpisodeRequest q;
    q.index = i;
    q.scenario = gp::ScenarioFromJson(r.scenario, "bench");
    q.origin = gp::OriginToJson(r.origin);
    requests.push_back(std::move(q));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const gp::EpisodeResult r = runner.Run(requests[k++ % requests.size()]);
    benchmark::DoNotOptimize(r.steps);
  }
  state.SetLabel(IntegratorName(state.range(0)));
}
BENCHMARK(BM_PaperEpisodeExplicit)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PaperCampaign(benchmark::State& state) {
  gp::Campaign c = Paper(IntegratorName(state.range(0)));
  c.episodes = 200;
  const auto dir = std::filesystem::temp_directory_path() / "gaitproof_bench_campaign";
  std::filesystem::create_directories(dir);
  std::int64_t episodes = 0;
  for (auto _ : state) {
    gp::RunOptions opt;
    opt.db_path = (dir / "results.db").string();
    std::filesystem::remove(opt.db_path);
    std::filesystem::remove(opt.db_path + "-wal");
    std::filesystem::remove(opt.db_path + "-shm");
    opt.threads = static_cast<int>(state.range(1));
    opt.progress = false;
    const gp::RunSummary s = gp::RunCampaign(c, opt);
    episodes += s.episodes;
  }
  state.SetLabel(std::string(IntegratorName(state.range(0))) + ", threads " + std::to_string(state.range(1)));
  state.counters["episodes_per_s"] = benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
  state.counters["s_per_10k_episodes"] = benchmark::Counter(
      static_cast<double>(episodes) / 10000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PaperCampaign)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
