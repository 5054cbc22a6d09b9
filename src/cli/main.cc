// gaitproof: verifies a biped walking controller in closed loop against interchangeable
// plants, in seeded Monte Carlo campaigns watched by runtime monitors.
//
// Exit codes: 0 success, 1 a verdict failed where a command judges, 2 bad input or usage,
// 3 a runtime failure.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "core/error.h"
#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine/runner.h"
#include "store/store.h"
#ifdef GAITPROOF_HAVE_REPORT
#include "report/commands.h"
#endif

namespace gp = gaitproof;
namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitVerdict = 1;
constexpr int kExitInput = 2;
constexpr int kExitRuntime = 3;

/// Re-runs episode `index` of the campaign stored in `db_path`, with a trace.
gp::EpisodeResult ReplayEpisode(const std::string& db_path, std::int64_t index, gp::Trace* trace,
                                gp::EpisodeResult* stored) {
  auto store = gp::ResultStore::Open(db_path, true);
  const gp::Manifest m = store->ReadManifest();
  const gp::Campaign c = gp::LoadResolvedCampaign(m.config, db_path + " (manifest)");
  if (gp::ConfigHash(c) != m.config_hash)
    throw gp::RuntimeFailure(db_path + ": the stored campaign does not hash to its config_hash");
  if (index < 0 || index >= c.episodes)
    throw gp::InputError(db_path + ": --episode " + std::to_string(index) + " is outside [0, " +
                         std::to_string(c.episodes) + ")");
  if (stored) *stored = store->Read(index);
  gp::EpisodeRunner runner(c);
  return runner.Run(index, trace);
}

int CmdRun(const std::string& campaign_file, std::string out_dir, int threads,
           std::int64_t episodes, std::int64_t seed, bool quiet) {
  gp::Campaign c = gp::LoadCampaign(campaign_file);
  if (episodes > 0) c.episodes = episodes;
  if (seed >= 0) c.seed = static_cast<std::uint64_t>(seed);
  if (out_dir.empty()) out_dir = (fs::path("reports") / "out" / c.name).string();
  const std::string db = (fs::path(out_dir) / "results.db").string();
  if (fs::exists(db))
    throw gp::InputError(db + ": a results database already exists; choose another --out or remove it");
  fs::create_directories(out_dir);
  gp::RunOptions opt;
  opt.db_path = db;
  opt.threads = threads;
  opt.progress = !quiet;
  const gp::RunSummary s = gp::RunCampaign(c, opt);
  {
    auto store = gp::ResultStore::Open(db, false);
    store->MarkComplete();
#ifdef GAITPROOF_HAVE_REPORT
    gp::WriteSummaryFiles(*store, out_dir);
#endif
  }
  std::printf("%s: %lld episodes, %lld falls (survival %.2f %%), %lld solver failures, %.1f s wall\n",
              c.name.c_str(), static_cast<long long>(s.episodes), static_cast<long long>(s.falls),
              s.episodes ? 100.0 * static_cast<double>(s.episodes - s.falls) / static_cast<double>(s.episodes) : 0.0,
              static_cast<long long>(s.failures), s.wall_time_s);
  std::printf("results: %s\n", db.c_str());
  return kExitOk;
}

int CmdExport(const std::string& db_path) {
  auto store = gp::ResultStore::Open(db_path, true);
  if (!store->IsComplete())
    std::fprintf(stderr, "warning: %s is an incomplete run\n", db_path.c_str());
  store->ForEach([](const gp::EpisodeResult& r) { std::cout << gp::ResultToJson(r).dump() << '\n'; });
  std::cout.flush();
  return kExitOk;
}

int CmdReplay(const std::string& db_path, std::int64_t index, const std::string& trace_file) {
  gp::Trace trace;
  gp::EpisodeResult stored;
  const gp::EpisodeResult again = ReplayEpisode(db_path, index, trace_file.empty() ? nullptr : &trace, &stored);
  if (!trace_file.empty()) trace.WriteCsv(trace_file);
  const auto a = gp::ResultToJson(again), b = gp::ResultToJson(stored);
  if (a != b) {
    std::fprintf(stderr, "episode %lld does NOT reproduce its database row\nstored:   %s\nreplayed: %s\n",
                 static_cast<long long>(index), b.dump().c_str(), a.dump().c_str());
    return kExitVerdict;
  }
  std::printf("episode %lld reproduces its database row (%s, fell: %s)\n", static_cast<long long>(index),
              again.status.c_str(), again.fell ? "yes" : "no");
  if (!trace_file.empty())
    std::printf("trace: %s (%zu ticks)\n", trace_file.c_str(), trace.rows.size());
  return kExitOk;
}

int CmdValidate(const std::string& campaign_file) {
  const gp::Campaign c = gp::LoadCampaign(campaign_file);
  std::printf("%s: valid campaign '%s' (plant %s, controller %s, %lld episodes, seed %llu, %zu faults, %zu requirements)\nconfig hash %s\n",
              campaign_file.c_str(), c.name.c_str(), c.plant.c_str(), c.controller.kind.c_str(),
              static_cast<long long>(c.episodes), static_cast<unsigned long long>(c.seed),
              c.faults.size(), c.requirements.set.requirements.size(), gp::ConfigHash(c).c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gaitproof: closed-loop verification of biped walking controllers"};
  app.require_subcommand(1);
  int exit_code = kExitOk;

  std::string campaign_file, out_dir, db_path, trace_file;
  int threads = 0;
  std::int64_t episodes = 0, seed = -1, episode = -1;
  bool quiet = false;

  auto* run = app.add_subcommand("run", "run a campaign and write its results database and summary");
  run->add_option("campaign", campaign_file, "campaign file (YAML)")->required();
  run->add_option("--out", out_dir, "output folder (default reports/out/<campaign name>/)");
  run->add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  run->add_option("--episodes", episodes, "override the campaign's episode count")->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000000000}));
  run->add_option("--seed", seed, "override the campaign's seed")->check(CLI::Range(std::int64_t{0}, std::int64_t{9007199254740992}));
  run->add_flag("--quiet", quiet, "no progress output");
  run->callback([&] { exit_code = CmdRun(campaign_file, out_dir, threads, episodes, seed, quiet); });

  auto* replay = app.add_subcommand("replay", "re-run one episode alone, check it reproduces its row, write its trace");
  replay->add_option("db", db_path, "results database")->required();
  replay->add_option("--episode", episode, "episode index")->required();
  replay->add_option("--trace", trace_file, "trace CSV to write (one row per control tick)");
  replay->callback([&] { exit_code = CmdReplay(db_path, episode, trace_file); });

  auto* exp = app.add_subcommand("export", "one JSON object per episode on stdout, ordered by index");
  exp->add_option("db", db_path, "results database")->required();
  exp->callback([&] { exit_code = CmdExport(db_path); });

  auto* val = app.add_subcommand("validate", "check a campaign file and everything it references");
  val->add_option("campaign", campaign_file, "campaign file (YAML)")->required();
  val->callback([&] { exit_code = CmdValidate(campaign_file); });

#ifdef GAITPROOF_HAVE_REPORT
  gp::ReportHooks hooks;
  hooks.replay_trace = [](const std::string& db, std::int64_t index) {
    gp::Trace t;
    ReplayEpisode(db, index, &t, nullptr);
    return t;
  };
  gp::RegisterReportCommands(app, hooks, exit_code);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitInput;
  } catch (const gp::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "runtime failure: %s\n", e.what());
    return kExitRuntime;
  }
  return exit_code;
}
