// The nightly page's cost: `history report` over 60 builds of 8 campaigns (1000 episodes per
// run, failing episode lists of a realistic size: survival 65 %, two requirements failing in
// every episode, as on the GTX-III plant).
//
//   ./bench_history --benchmark_min_time=1
//
// BM_HistoryReport is the whole command (open the history, read, analyse, render, write
// nightly.html and nightly.json); BM_HistoryRender the analysis and the page alone.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "report/history.h"
#include "store/history_store.h"

namespace gp = gaitproof;
namespace fs = std::filesystem;

namespace {

constexpr int kBuilds = 60;
constexpr int kCampaigns = 8;
constexpr std::int64_t kEpisodes = 1000;

nlohmann::json Summary(int campaign, int build, std::mt19937_64& rng) {
  std::bernoulli_distribution fall(0.35);
  std::vector<std::int64_t> falls, all;
  for (std::int64_t i = 0; i < kEpisodes; ++i) {
    if (fall(rng)) falls.push_back(i);
    all.push_back(i);
  }
  auto req = [](const char* id, const std::vector<std::int64_t>& failing) {
    return nlohmann::json{{"id", id}, {"unit", "m"}, {"k", failing.size()}, {"n", kEpisodes},
                          {"worst_margin", -0.01}, {"worst_episode", failing.empty() ? 0 : failing[0]},
                          {"failing", failing}};
  };
  return {{"campaign", "campaign-" + std::to_string(campaign)},
          {"plant", campaign % 2 ? "gtx3" : "lipm"},
          {"seed", 2025},
          {"planned", kEpisodes},
          {"episodes", kEpisodes},
          {"survived", kEpisodes - static_cast<std::int64_t>(falls.size())},
          {"falls", falls.size()},
          {"status", {{"ok", kEpisodes}}},
          {"protocol_hash_without_seed", "p" + std::to_string(campaign)},
          {"controller", {{"kind", "capture_step"}}},
          {"robot_limits", nullptr},
          {"episode_time_s", 300.0 + build},
          {"database", "/nightly/" + std::to_string(build) + "/campaign-" + std::to_string(campaign) + "/results.db"},
          {"not_survived", falls},
          {"requirements", {req("ZMP-01", all), req("CP-01", all), req("FALL-01", falls), req("SOLVER-01", {})}}};
}

const std::string& History() {
  static const std::string path = [] {
    const fs::path dir = fs::temp_directory_path() / "gaitproof_bench_history";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string p = (dir / "history.db").string();
    auto store = gp::HistoryStore::Open(p, true);
    std::mt19937_64 rng(7);
    for (int b = 1; b <= kBuilds; ++b) {
      std::vector<gp::HistoryEntry> entries;
      for (int c = 0; c < kCampaigns; ++c) {
        gp::HistoryEntry e;
        e.campaign = "campaign-" + std::to_string(c);
        e.config_hash = "h" + std::to_string(c);
        e.code_version = "v" + std::to_string(b);
        e.run_created_utc = "2026-01-01T00:00:" + std::to_string(b);
        e.appended_utc = e.run_created_utc;
        e.source = "results.db";
        e.summary = Summary(c, b, rng);
        entries.push_back(std::move(e));
      }
      store->Append(entries, nullptr);
    }
    return p;
  }();
  return path;
}

void BM_HistoryReport(benchmark::State& state) {
  const std::string h = History();
  const std::string out = (fs::path(h).parent_path() / "page").string();
  for (auto _ : state) {
    std::ostringstream os;
    benchmark::DoNotOptimize(gp::RunHistoryReport({h, out, 0.01, 60, {}}, os));
  }
  state.counters["html_bytes"] = static_cast<double>(fs::file_size(fs::path(out) / "nightly.html"));
}
BENCHMARK(BM_HistoryReport)->Unit(benchmark::kMillisecond);

void BM_HistoryRender(benchmark::State& state) {
  const auto entries = gp::HistoryStore::OpenReadOnly(History())->ReadAll();
  for (auto _ : state) {
    const auto series = gp::AnalyzeHistory(entries, 0.01);
    benchmark::DoNotOptimize(gp::NightlyHtml(series, History(), 0.01, 60).size());
  }
}
BENCHMARK(BM_HistoryRender)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
