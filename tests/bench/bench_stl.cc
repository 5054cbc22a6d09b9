// Cost of formula requirements (monitors/stl_requirement.h, docs/requirements.md §8): a LIPM
// paper episode (closed-form integrator) and a GTX-III paper episode, each with its campaign's
// requirement set and with the formulas of spec/requirements/walking_gtx3.yaml added; and the
// online evaluator alone per sample.
//
//   ./bench_stl --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Arg(0): the campaign's set; Arg(1): with the formulas added. A runner runs one episode before
// the timed ones: what is timed is the steady cost per episode of a runner that runs many (as a
// campaign does); its first episode also compiles the formulas (BM_LipmOneEpisode/1/0).
//
// Instructions of one episode (BM_LipmOneEpisode/<formulas>/<warm>: episode 0, after one other
// episode of the same runner when warm = 1), counted by callgrind between the toggles only:
//
//   valgrind --tool=callgrind --collect-atstart=no ./bench_stl --benchmark_filter='BM_LipmOneEpisode/1/1$'

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#endif
#endif
#ifndef CALLGRIND_TOGGLE_COLLECT
#define CALLGRIND_TOGGLE_COLLECT
#endif

#include "stl/stl.h"
#include "stl/stl_online.h"
#include "engine/campaign.h"
#include "engine/episode.h"
#include "monitors/stl_signals.h"
#include "plants/lipm/lipm_plant.h"

namespace gp = gaitproof;

namespace {

const std::string kRoot = GAITPROOF_SOURCE_DIR;

gp::Campaign WithFormulas(gp::Campaign c, bool formulas) {
  if (!formulas) return c;
  const gp::RequirementSet extra = gp::LoadRequirementSet(kRoot + "/spec/requirements/walking_gtx3.yaml");
  for (const gp::Requirement& r : extra.requirements)
    if (!r.stl.empty()) c.requirements.set.requirements.push_back(r);
  for (const auto& [k, v] : extra.constants.values) c.requirements.set.constants.values[k] = v;
  return c;
}

void RunEpisodes(benchmark::State& state, const gp::Campaign& c) {
  gp::EpisodeRunner runner(c);
  benchmark::DoNotOptimize(runner.Run(63).steps);  // the runner's first episode, not timed
  std::int64_t index = 0, ticks = 0;
  for (auto _ : state) {
    const gp::EpisodeResult r = runner.Run(index++ % 64);
    ticks += static_cast<std::int64_t>(r.sim_time_s / c.controller.period_s + 0.5);
    benchmark::DoNotOptimize(r.steps);
  }
  state.counters["us_per_tick"] = benchmark::Counter(
      static_cast<double>(ticks), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
  state.SetLabel(state.range(0) ? "with formulas" : "campaign set");
}

void BM_LipmPaperEpisode(benchmark::State& state) {
  gp::Campaign c = gp::LoadCampaign(kRoot + "/campaigns/paper_lipm.yaml");
  c.plant_options.Get<gp::LipmOptions>("lipm").integrator = "closed_form";
  RunEpisodes(state, WithFormulas(c, state.range(0) != 0));
}
BENCHMARK(BM_LipmPaperEpisode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_LipmOneEpisode(benchmark::State& state) {
  gp::Campaign c = gp::LoadCampaign(kRoot + "/campaigns/paper_lipm.yaml");
  c.plant_options.Get<gp::LipmOptions>("lipm").integrator = "closed_form";
  const gp::Campaign cf = WithFormulas(c, state.range(0) != 0);
  for (auto _ : state) {
    gp::EpisodeRunner runner(cf);
    if (state.range(1)) benchmark::DoNotOptimize(runner.Run(63).steps);
    CALLGRIND_TOGGLE_COLLECT;
    const gp::EpisodeResult r = runner.Run(0);
    CALLGRIND_TOGGLE_COLLECT;
    benchmark::DoNotOptimize(r.steps);
  }
  state.SetLabel(std::string(state.range(0) ? "with formulas" : "campaign set") +
                 (state.range(1) ? ", a later episode" : ", the first episode"));
}
BENCHMARK(BM_LipmOneEpisode)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Iterations(1)
    ->Unit(benchmark::kMillisecond);

void BM_Gtx3PaperEpisode(benchmark::State& state) {
  gp::Campaign c;
  try {
    c = gp::LoadCampaign(kRoot + "/campaigns/paper_gtx3.yaml");
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  RunEpisodes(state, WithFormulas(c, state.range(0) != 0));
}
BENCHMARK(BM_Gtx3PaperEpisode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(8);

// The evaluator alone: one sample of two signals through a formula with windows of w samples.
void BM_OnlineSample(benchmark::State& state) {
  const std::vector<gp::stl::Signal> signals = {{"x", "m"}, {"y", "m"}};
  const std::string w = std::to_string(state.range(0));
  gp::stl::Formula f = gp::stl::Parse("always ((not historically[0," + w + "] (x < 0)) and (x > 0 until[0," + w +
                                          "] y > 0) and eventually[0," + w + "] y > -1)", signals);
  gp::stl::Discretise(f, 1.0);
  gp::stl::OnlineEvaluator ev(f);
  double sink = 0.0;
  auto add = [](void* ctx, std::int64_t, double v) { *static_cast<double*>(ctx) += v; };
  std::int64_t k = 0;
  for (auto _ : state) {
    const double row[2] = {std::sin(0.1 * static_cast<double>(k)), std::cos(0.37 * static_cast<double>(k))};
    ev.Push(row, add, &sink);
    ++k;
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_OnlineSample)->Arg(4)->Arg(64)->Arg(1024);

}  // namespace

BENCHMARK_MAIN();
