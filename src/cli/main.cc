// gaitproof: verifies a biped walking controller in closed loop against interchangeable
// plants, in seeded Monte Carlo campaigns watched by runtime monitors.
//
// Exit codes: 0 success, 1 a verdict failed where a command judges, 2 bad input or usage,
// 3 a runtime failure, 130 a run interrupted by SIGINT/SIGTERM (its finished episodes are
// committed; `run ... --resume` continues it).
#include <CLI/CLI.hpp>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/process.h"
#include "core/error.h"
#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine/faults.h"
#include "engine/replay.h"
#include "engine/runner.h"
#include "engine/sweep.h"
#include "cli/stl_command.h"
#include "store/folder_lock.h"
#include "store/store.h"
#ifdef GAITPROOF_HAVE_REPORT
#include "cli/replay_html.h"
#include "cli/report_commands.h"
#include "report/summary.h"
#endif
#ifdef GAITPROOF_HAVE_ANALYSIS
#include "cli/analysis_commands.h"
#endif
#ifdef GAITPROOF_HAVE_MPI
#include <mpi.h>
#endif

namespace gp = gaitproof;
namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitVerdict = 1;
constexpr int kExitInput = 2;
constexpr int kExitRuntime = 3;

constexpr int kExitInterrupted = 130;

// Set by SIGINT/SIGTERM during `run`; a second signal kills at once (SA_RESETHAND).
std::atomic<bool>& g_stop = gp::cli::StopFlag();
using gp::cli::InstallStopHandlers;

using gp::cli::StopWatchdog;


struct RunArgs {
  std::string campaign_file, out_dir, shard;
  int threads{0};
  std::int64_t episodes{0}, seed{-1};
  bool quiet{false}, resume{false}, isolate{false};
};

/// The command that continues an interrupted run.
std::string ResumeCommand(const RunArgs& a, const std::string& out_dir) {
  std::string cmd = "gaitproof run " + a.campaign_file + " --out " + out_dir + " --resume";
  if (!a.shard.empty()) cmd += " --shard " + a.shard;
  if (a.episodes > 0) cmd += " --episodes " + std::to_string(a.episodes);
  if (a.seed >= 0) cmd += " --seed " + std::to_string(a.seed);
  if (a.threads > 0) cmd += " --threads " + std::to_string(a.threads);
  if (a.isolate) cmd += " --isolate";
  return cmd;
}

using gp::cli::LocalProcessesFromEnv;
using gp::cli::MpiRankFromEnv;
using gp::cli::MpiWorldSizeFromEnv;

/// Prints the warning line for every fault that never took effect; returns their number.
std::size_t WarnIneffective(const nlohmann::json& coverage) {
  if (!coverage.is_object()) return 0;
  const auto& bad = coverage["ineffective"];
  for (const auto& key : bad)
    std::fprintf(stderr, "WARNING: fault %s never took effect in any of %lld episodes (no signal changed); "
                         "recorded in run_info.fault_coverage.ineffective\n",
                 key.get<std::string>().c_str(), static_cast<long long>(coverage["episodes"].get<std::int64_t>()));
  return bad.size();
}

void PrintSummary(const std::string& name, const std::string& db, const gp::StoreTotals& t, double wall_s) {
  // Crashes exist only in isolated runs; the line of any other run is what it always was.
  const std::string crashes = t.crashes > 0 ? ", " + std::to_string(t.crashes) + " crashes" : std::string();
  std::printf("%s: %lld episodes, %lld falls (survival %.2f %%), %lld solver failures, %lld timeouts%s, %.1f s wall\n",
              name.c_str(), static_cast<long long>(t.episodes), static_cast<long long>(t.falls),
              t.episodes ? 100.0 * static_cast<double>(t.episodes - t.falls) / static_cast<double>(t.episodes) : 0.0,
              static_cast<long long>(t.not_ok - t.timeouts - t.crashes), static_cast<long long>(t.timeouts),
              crashes.c_str(), wall_s);
  std::printf("results: %s\n", db.c_str());
  std::fflush(stdout);
}

nlohmann::json CliProvenance() {
  nlohmann::json p;
  p["cli11"] = CLI11_VERSION;
#ifdef GAITPROOF_HAVE_MPI
  p["mpi_build"] = GAITPROOF_MPI_VERSION;
#else
  p["mpi_build"] = "not built";
#endif
  return p;
}

/// Writes the summary files of a complete whole-campaign database. It only reads, so it opens
/// the database read-only: a writable open sets the WAL journal mode, which needs an exclusive
/// lock, and a reader that began after the writer closed (the file is then in rollback mode)
/// would make it wait and fail with "database is locked" although every episode is stored.
void FinishOutputs(const std::string& db, const std::string& out_dir) {
#ifdef GAITPROOF_HAVE_REPORT
  auto store = gp::ResultStore::Open(db, true);
  gp::WriteSummaryFiles(*store, out_dir);
#else
  (void)db;
  (void)out_dir;
#endif
}

/// Merges shard databases into `out_db`, recording the campaign's fault coverage in it.
nlohmann::json MergeInto(const std::string& out_db, const std::vector<std::string>& shards) {
  nlohmann::json coverage;
  gp::ResultStore::Merge(out_db, shards, [&](gp::ResultStore& store) {
    const gp::Manifest m = store.ReadManifest();
    const gp::Campaign c = gp::LoadResolvedCampaign(m.config, out_db + " (manifest)");
    coverage = gp::RecordFaultCoverage(c, store);
  });
  return coverage;
}

/// One process's part of `run` (the whole campaign, a --shard, or an MPI rank's shard).
struct LocalRun {
  int code{kExitOk};
  std::string error;
  gp::RunSummary summary;
};

/// Runs `f`; an InputError or other exception becomes r's exit code and message.
template <class F>
void CatchInto(LocalRun* r, F&& f) {
  try {
    f();
  } catch (const gp::InputError& e) {
    r->code = kExitInput;
    r->error = std::string("error: ") + e.what();
  } catch (const std::exception& e) {
    r->code = kExitRuntime;
    r->error = std::string("runtime failure: ") + e.what();
  }
}

LocalRun RunLocal(const gp::Campaign& c, const gp::RunOptions& opt) {
  LocalRun r;
  CatchInto(&r, [&] {
    r.summary = gp::RunCampaign(c, opt);
    if (r.summary.interrupted) r.code = kExitInterrupted;
  });
  return r;
}

/// Where a run writes: the output folder, the campaign's database, this process's database
/// (a shard's own under --shard) and the number of MPI processes it was launched as.
struct RunPlace {
  std::string out_dir;
  std::string db;
  std::string my_db;
  gp::ShardSpec shard;
  int world{1};
};

/// Loads the campaign with the command's overrides and decides where it runs; refuses (InputError)
/// what cannot run, before anything is created.
RunPlace PlanRun(const RunArgs& a, gp::Campaign* c) {
  *c = gp::LoadCampaign(a.campaign_file);
  if (a.episodes > 0) c->episodes = a.episodes;
  if (a.seed >= 0) c->seed = static_cast<std::uint64_t>(a.seed);
  RunPlace p;
  p.out_dir = a.out_dir.empty() ? (fs::path("reports") / "out" / c->name).string() : a.out_dir;
  p.world = MpiWorldSizeFromEnv();
  if (!a.shard.empty()) p.shard = gp::ShardSpec::Parse(a.shard, "--shard");
  if (p.world > 1 && !a.shard.empty())
    throw gp::InputError("--shard " + a.shard + " under mpirun: the ranks already split the campaign; drop --shard");
#ifndef GAITPROOF_HAVE_MPI
  if (p.world > 1)
    throw gp::InputError("launched as one of " + std::to_string(p.world) +
                         " MPI processes, but this gaitproof was built without MPI: every process would "
                         "run the whole campaign (rebuild with libopenmpi-dev, or use --shard K/N)");
#endif
  p.db = (fs::path(p.out_dir) / "results.db").string();
  const std::string shard_db =
      (fs::path(p.out_dir) / ("shard-" + std::to_string(p.shard.k) + "-of-" + std::to_string(p.shard.n) + ".db")).string();
  p.my_db = p.shard.n > 1 ? shard_db : p.db;
  {
    std::error_code ec;
    const fs::file_status st = fs::status(p.out_dir, ec);
    if (fs::exists(st) && !fs::is_directory(st))
      throw gp::InputError("--out " + p.out_dir + ": exists and is not a folder (expected an output folder)");
  }
  if (p.world == 1 && !a.resume && fs::exists(p.my_db))
    throw gp::InputError(p.my_db + ": a results database already exists; choose another --out, remove it, or continue it with --resume");
  return p;
}

/// `run` in one process (the whole campaign or one --shard).
int RunInProcess(const RunArgs& a, const gp::Campaign& c, const RunPlace& p, gp::RunOptions opt) {
  // One writer per database: the folder's lock is taken before anything is written in it and
  // held until the run ends. A refused run removes what it created (its lock file, and the
  // folder when it made it).
  bool made_folder = false;
  {
    std::error_code ec;
    made_folder = fs::create_directories(p.out_dir, ec);
    if (ec) throw gp::InputError("--out " + p.out_dir + ": cannot create the output folder: " + ec.message());
  }
  auto undo_folder = [&] {
    std::error_code ec;
    if (made_folder) fs::remove(p.out_dir, ec);  // only when empty
  };
  std::optional<gp::FolderLock> lock;
  bool db_existed = false;
  try {
    lock.emplace(gp::FolderLock::Acquire(p.my_db));
    if (!a.resume && fs::exists(p.my_db))
      throw gp::InputError(p.my_db + ": a results database already exists; choose another --out, remove it, or continue it with --resume");
    db_existed = fs::exists(p.my_db);
  } catch (...) {
    if (lock) lock->ReleaseAndRemove();
    undo_folder();
    throw;
  }
  opt.db_path = p.my_db;
  opt.shard = p.shard;
  InstallStopHandlers();
  const LocalRun r = [&] {
    StopWatchdog watchdog;
    return RunLocal(c, opt);
  }();
  if (!r.error.empty()) std::fprintf(stderr, "%s\n", r.error.c_str());
  if (r.code == kExitInput) {
    if (!db_existed) {  // a database this run created and then refused to fill
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(p.my_db + suffix, ec);
    }
    lock->ReleaseAndRemove();
    undo_folder();
    return r.code;
  }
  if (r.code != kExitOk && r.code != kExitInterrupted) {
    lock->ReleaseAndRemove();  // what was committed stays; --resume continues it
    return r.code;
  }
  auto store = gp::ResultStore::Open(p.my_db, true);
  PrintSummary(c.name + (p.shard.n > 1 ? " shard " + a.shard : std::string()), p.my_db, store->Totals(),
               r.summary.wall_time_s);
  store.reset();
  if (r.code == kExitInterrupted) {
    std::fprintf(stderr, "interrupted: %lld of %lld episodes stored in %s; continue with:\n  %s\n",
                 static_cast<long long>(r.summary.episodes), static_cast<long long>(r.summary.expected),
                 p.my_db.c_str(), ResumeCommand(a, p.out_dir).c_str());
    lock->ReleaseAndRemove();
    return kExitInterrupted;
  }
  WarnIneffective(r.summary.fault_coverage);
  if (p.shard.n == 1) FinishOutputs(p.db, p.out_dir);
  lock->ReleaseAndRemove();
  return kExitOk;
}

#ifdef GAITPROOF_HAVE_MPI
/// Rank 0's merge of the ranks' databases into `db` (removing them); returns the exit code and
/// the campaign's fault coverage in *coverage.
int MergeRanks(const std::string& db, const fs::path& shard_dir, int size, nlohmann::json* coverage) {
  std::vector<std::string> shards;
  for (int k = 0; k < size; ++k)
    shards.push_back((shard_dir / ("rank-" + std::to_string(k) + "-of-" + std::to_string(size) + ".db")).string());
  try {
    *coverage = MergeInto(db, shards);
    for (const auto& s : shards) {
      fs::remove(s);
      fs::remove(s + "-wal");
      fs::remove(s + "-shm");
    }
    fs::remove(shard_dir);  // only if empty
  } catch (const gp::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "runtime failure: %s\n", e.what());
    return kExitRuntime;
  }
  return kExitOk;
}

/// This rank's shard of the campaign, run into its own database once rank 0 holds the folder.
LocalRun RunRankShard(int rank, const std::string& db, const fs::path& shard_dir, const gp::Campaign& c,
                      const gp::RunOptions& opt) {
  LocalRun r;
  // One writer here too: rank 0 takes the lock of the folder's results.db first and tells the
  // others; only then does each rank take the lock of its own database. A second job (MPI or
  // not) into the folder is refused at once, as a whole: were the rank locks taken without
  // waiting for rank 0, two jobs started together could each win one rank's lock and both fail.
  std::optional<gp::FolderLock> rank_lock, folder_lock;
  if (rank == 0) CatchInto(&r, [&] {
    fs::create_directories(shard_dir);
    folder_lock.emplace(gp::FolderLock::Acquire(db));
  });
  int folder_code = r.code;
  MPI_Bcast(&folder_code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (folder_code != kExitOk) {
    r.code = folder_code;  // rank 0 names the reason
  } else {
    CatchInto(&r, [&] {
      fs::create_directories(shard_dir);
      rank_lock.emplace(gp::FolderLock::Acquire(opt.db_path));
    });
  }
  if (r.code == kExitOk) {
    InstallStopHandlers();
    StopWatchdog watchdog;
    r = RunLocal(c, opt);
  }
  // The rank's database is written; its lock file goes so that the shards folder can go.
  if (rank_lock) rank_lock->ReleaseAndRemove();
  if (!r.error.empty()) std::fprintf(stderr, "rank %d: %s\n", rank, r.error.c_str());
  return r;
}

/// `run` under mpirun: rank r runs shard r of R into its own database under out/shards/, and
/// rank 0 merges them into out/results.db once every rank has finished (the same code path and
/// the same completeness check as --shard and `merge`; no results travel over MPI).
int RunUnderMpi(const RunArgs& a, const gp::Campaign& c, const RunPlace& p, gp::RunOptions opt) {
  const std::string& db = p.db;
  if (fs::exists(db)) {
    auto store = gp::ResultStore::Open(db, true);
    const gp::Manifest m = store->ReadManifest();
    if (!a.resume)
      throw gp::InputError(db + ": a results database already exists; choose another --out, remove it, or continue it with --resume");
    if (m.config_hash != gp::ConfigHash(c))
      throw gp::InputError(db + ": cannot resume: the database holds config hash " + m.config_hash +
                           ", the campaign given now hashes to " + gp::ConfigHash(c));
    if (!store->IsComplete())
      throw gp::InputError(db + ": a partial single-process run; continue it without mpirun");
    if (MpiRankFromEnv() == 0) PrintSummary(c.name, db, store->Totals(), 0.0);
    return kExitOk;
  }
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  char lib[MPI_MAX_LIBRARY_VERSION_STRING];
  int lib_len = 0;
  MPI_Get_library_version(lib, &lib_len);
  std::string lib_version(lib, static_cast<std::size_t>(lib_len));
  while (!lib_version.empty() && (lib_version.back() == '\n' || lib_version.back() == '\0')) lib_version.pop_back();
  opt.extra_provenance["mpi_runtime"] = lib_version;
  opt.extra_provenance["mpi_ranks"] = size;

  const fs::path shard_dir = fs::path(p.out_dir) / "shards";
  opt.shard = {rank, size};
  opt.db_path = (shard_dir / ("rank-" + std::to_string(rank) + "-of-" + std::to_string(size) + ".db")).string();
  if (a.threads == 0) {
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    opt.threads = std::max(1, hw / LocalProcessesFromEnv());
  }
  opt.progress = !a.quiet && rank == 0;
  opt.progress_label = "rank 0/" + std::to_string(size) + ": ";
  const LocalRun r = RunRankShard(rank, db, shard_dir, c, opt);
  int worst = 0;
  MPI_Allreduce(&r.code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  int merged = worst;
  nlohmann::json coverage;
  if (worst == kExitOk && rank == 0) merged = MergeRanks(db, shard_dir, size, &coverage);
  MPI_Bcast(&merged, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  if (rank != 0) return merged;
  if (worst == kExitInterrupted) {
    std::fprintf(stderr, "interrupted: the ranks' finished episodes are stored under %s; continue with:\n  mpirun -np %d %s\n",
                 shard_dir.string().c_str(), size, ResumeCommand(a, p.out_dir).c_str());
    return kExitInterrupted;
  }
  if (merged != kExitOk) return merged;
  {
    auto store = gp::ResultStore::Open(db, true);
    PrintSummary(c.name + " (" + std::to_string(size) + " MPI ranks)", db, store->Totals(), r.summary.wall_time_s);
  }
  WarnIneffective(coverage);
  FinishOutputs(db, p.out_dir);
  return kExitOk;
}
#endif

int CmdRun(const RunArgs& a) {
  gp::Campaign c;
  const RunPlace p = PlanRun(a, &c);
  gp::RunOptions opt;
  opt.threads = a.threads;
  opt.progress = !a.quiet;
  opt.resume = a.resume;
  opt.isolate = a.isolate;
  opt.stop = &g_stop;
  opt.extra_provenance = CliProvenance();
  if (p.world == 1) return RunInProcess(a, c, p, opt);
#ifdef GAITPROOF_HAVE_MPI
  return RunUnderMpi(a, c, p, opt);
#else
  return kExitInput;  // unreachable: refused by PlanRun
#endif
}

int CmdMerge(const std::string& out_db, const std::vector<std::string>& shards) {
  const nlohmann::json coverage = MergeInto(out_db, shards);
  auto store = gp::ResultStore::Open(out_db, true);
  PrintSummary(store->ReadManifest().campaign_name + " (merged from " + std::to_string(shards.size()) + " shards)",
               out_db, store->Totals(), 0.0);
  store.reset();
  WarnIneffective(coverage);
  FinishOutputs(out_db, fs::path(out_db).parent_path().empty() ? std::string(".") : fs::path(out_db).parent_path().string());
  return kExitOk;
}

int CmdStatus(const std::string& db_path) {
  auto store = gp::ResultStore::Open(db_path, true);
  const gp::Manifest m = store->ReadManifest();
  const auto shard = store->GetInfo("shard");
  gp::ShardSpec s;
  if (shard) s = {(*shard)["k"].get<std::int64_t>(), (*shard)["n"].get<std::int64_t>()};
  const gp::StoreTotals t = store->Totals();
  std::printf("%s: campaign '%s', config hash %s\n", db_path.c_str(), m.campaign_name.c_str(), m.config_hash.c_str());
  const std::string kind = store->Kind();
  if (kind != "sampled") {
    // A search's or a study's episodes are chosen as it goes: their number is its own, not the
    // campaign's episode count.
    std::printf("episodes: %lld stored by %s (chosen episodes, not the campaign's %lld), %s\n",
                static_cast<long long>(t.episodes), kind.c_str(), static_cast<long long>(m.episodes),
                store->IsComplete() ? "complete" : "incomplete (interrupted or still running; continue it with --resume)");
  } else {
    std::printf("episodes: %lld of %lld stored%s, %s\n", static_cast<long long>(t.episodes),
                static_cast<long long>(s.Size(m.episodes)),
                shard ? (" (shard " + std::to_string(s.k) + "/" + std::to_string(s.n) + ")").c_str() : "",
                store->IsComplete() ? "complete" : "incomplete");
  }
  std::printf("falls: %lld, not ok: %lld (timeouts %lld)\n", static_cast<long long>(t.falls),
              static_cast<long long>(t.not_ok), static_cast<long long>(t.timeouts));
  if (const auto cov = store->GetInfo("fault_coverage"))
    for (const auto& k : (*cov)["ineffective"]) std::printf("ineffective fault: %s\n", k.get<std::string>().c_str());
  return kExitOk;
}

int CmdExport(const std::string& db_path) {
  auto store = gp::ResultStore::Open(db_path, true);
  if (store->Kind() == "sampled" && !store->IsComplete())
    std::fprintf(stderr, "warning: %s is an incomplete run\n", db_path.c_str());
  // Chosen episodes carry their origin and scenario in the export; sampled ones are a pure
  // function of their index, and their lines are what they have always been.
  store->ForEach([](const gp::EpisodeResult& r) { std::cout << gp::ResultToJson(r).dump() << '\n'; },
                 store->Kind() != "sampled");
  std::cout.flush();
  return kExitOk;
}

/// The replay page options of `replay` (cli/replay_html.h).
struct ReplayPageArgs {
  std::string html_file, against_db, html_dir;
  std::vector<std::int64_t> episodes;
};

int CmdReplay(const std::string& db_path, std::int64_t index, const std::string& trace_file, const ReplayPageArgs& page) {
#ifdef GAITPROOF_HAVE_REPORT
  if (!page.episodes.empty()) {
    const std::size_t ok = gp::WriteReplayPages(db_path, page.episodes, page.html_dir, page.against_db, gp::ReplayStoredEpisode);
    std::printf("replay pages: %zu in %s (%zu of them reproduce their database row)\n",
                std::set<std::int64_t>(page.episodes.begin(), page.episodes.end()).size(), page.html_dir.c_str(), ok);
    return kExitOk;
  }
  if (!page.html_file.empty()) gp::CheckOutputFile(page.html_file);
#endif
  gp::Trace trace;
  gp::EpisodeResult stored;
  const bool traced = !trace_file.empty() || !page.html_file.empty();
  const gp::EpisodeResult again = gp::ReplayStoredEpisode(db_path, index, traced ? &trace : nullptr, &stored);
#ifdef GAITPROOF_HAVE_REPORT
  if (!page.html_file.empty())
    gp::WriteReplayPage(db_path, index, trace, again, page.against_db, gp::ReplayStoredEpisode, page.html_file);
#endif
  if (!trace_file.empty()) trace.WriteCsv(trace_file);
  if (!gp::Reproduces(stored, again)) {
    std::fprintf(stderr, "episode %lld does NOT reproduce its database row\nstored:   %s\nreplayed: %s\n",
                 static_cast<long long>(index), gp::ResultToJson(stored).dump().c_str(),
                 gp::ResultToJson(again).dump().c_str());
    return kExitVerdict;
  }
  std::printf("episode %lld reproduces its database row (%s, fell: %s)\n", static_cast<long long>(index),
              gp::StatusName(again.status), again.fell ? "yes" : "no");
  if (!trace_file.empty())
    std::printf("trace: %s (%zu ticks)\n", trace_file.c_str(), trace.rows.size());
  if (!page.html_file.empty()) std::printf("replay page: %s\n", page.html_file.c_str());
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

namespace gaitproof::cli {

namespace {

/// What the commands registered in RegisterAllCommands read from the command line.
struct CoreArgs {
  std::string campaign_file, db_path, trace_file, merge_out;
  std::vector<std::string> merge_inputs;
  RunArgs ra;
  std::int64_t episode{-1};
  ReplayPageArgs page;
};

}  // namespace

std::shared_ptr<void> RegisterAllCommands(CLI::App& app, int& exit_code) {
  app.require_subcommand(1);
  auto args = std::make_shared<CoreArgs>();
  std::string& campaign_file = args->campaign_file;
  std::string& db_path = args->db_path;
  std::string& trace_file = args->trace_file;
  std::string& merge_out = args->merge_out;
  std::vector<std::string>& merge_inputs = args->merge_inputs;
  RunArgs& ra = args->ra;
  std::int64_t& episode = args->episode;

  auto* run = app.add_subcommand("run", "run a campaign and write its results database and summary");
  run->footer(
      "Exit codes: 0 done, 2 bad input (nothing written), 3 runtime failure, 130 interrupted by\n"
      "SIGINT/SIGTERM: the episodes in flight finish and are committed, and the resume command is\n"
      "printed. --resume continues a run (killed, even by SIGKILL, or interrupted): only the absent\n"
      "episodes run; a database of another config hash is refused, naming both hashes.\n"
      "--shard K/N runs the episodes i with i mod N == K (0 <= K < N) into OUT/shard-K-of-N.db;\n"
      "`gaitproof merge OUT/results.db OUT/shard-*.db` joins them. Under `mpirun -np R` the R ranks\n"
      "split the campaign the same way and rank 0 merges into OUT/results.db.\n"
      "A fault that never took effect in any episode prints a WARNING line (exit code unchanged)\n"
      "and is listed in the database's run_info 'fault_coverage' entry, key 'ineffective'.");
  // Every value goes through the shared option layer (cli/options.h): an empty value is a
  // mistake, never "the default" or "0"; numbers are checked as written, within their bounds.
  namespace opt = gp::cli;
  opt::AddInput(run, "campaign", &ra.campaign_file, "campaign file (YAML)")->required();
  opt::AddOutput(run, "--out", &ra.out_dir, "output folder (default reports/out/<campaign name>/)");
  opt::AddThreads(run, &ra.threads, "worker threads (default: all cores, shared among MPI ranks)");
  opt::AddInteger(run, "--episodes", &ra.episodes, 1, opt::kMaxEpisodes, "override the campaign's episode count");
  opt::AddSeed(run, &ra.seed, "override the campaign's seed");
  opt::AddText(run, "--shard", &ra.shard, "run only shard K of N (K/N, 0 <= K < N, strided: i mod N == K)");
  run->add_flag("--resume", ra.resume, "continue the run stored in --out (start it if absent)");
  run->add_flag("--isolate", ra.isolate, "run each episode in a worker process: a crash or a hung episode is that episode's row (status crash or timeout) and the run goes on");
  run->add_flag("--quiet", ra.quiet, "no progress output");
  run->callback([&] { exit_code = CmdRun(ra); });

  auto* merge = app.add_subcommand("merge", "join shard databases into one, checking every episode is present exactly once");
  merge->footer("Refuses (exit 2, writing nothing) shards of different config hashes, a missing index or a doubled one.");
  opt::AddOutput(merge, "out", &merge_out, "merged results database to write (must not exist)")->required();
  opt::AddInputs(merge, "shards", &merge_inputs, "shard databases")->required();
  merge->callback([&] { exit_code = CmdMerge(merge_out, merge_inputs); });

  auto* status = app.add_subcommand("status", "how far a (possibly running) results database is");
  opt::AddInput(status, "db", &db_path, "results database")->required();
  status->callback([&] { exit_code = CmdStatus(db_path); });

  auto* replay = app.add_subcommand("replay", "re-run one episode alone, check it reproduces its row, write its trace");
  opt::AddInput(replay, "db", &db_path, "results database")->required();
  ReplayPageArgs& page_args = args->page;
  auto* episode_opt = opt::AddInteger(replay, "--episode", &episode, 0, std::numeric_limits<std::int64_t>::max(),
                                      "episode index (a sampled index, or the row of a chosen episode)");
  opt::AddOutput(replay, "--trace", &trace_file, "trace CSV to write (one row per control tick)");
#ifdef GAITPROOF_HAVE_REPORT
  opt::AddOutput(replay, "--html", &page_args.html_file, "replay page to write: the episode in 3D with its overlays and panels (docs/replay.md)");
  opt::AddInput(replay, "--against", &page_args.against_db, "with --html or --html-dir: the same episode of this database beside it on one clock");
  auto* episodes_opt = replay->add_option("--episodes", page_args.episodes, "episode indices I,J,... whose replay pages to write into --html-dir")->delimiter(',')->excludes(episode_opt);
  auto* dir_opt = opt::AddOutput(replay, "--html-dir", &page_args.html_dir, "folder for the pages of --episodes (created if absent)");
  episodes_opt->needs(dir_opt);
  dir_opt->needs(episodes_opt);
#endif
  replay->callback([&, episode_opt] {
    if (!page_args.against_db.empty() && page_args.html_file.empty() && page_args.html_dir.empty())
      throw gp::InputError("replay: --against needs --html or --html-dir");
    if (episode_opt->count() == 0 && page_args.episodes.empty())
      throw gp::InputError("replay: --episode is required (or --episodes with --html-dir)");
    exit_code = CmdReplay(db_path, episode, trace_file, page_args);
  });

  auto* exp = app.add_subcommand("export", "one JSON object per episode on stdout, ordered by index");
  opt::AddInput(exp, "db", &db_path, "results database")->required();
  exp->callback([&] { exit_code = CmdExport(db_path); });

  auto* val = app.add_subcommand("validate", "check a campaign file and everything it references");
  opt::AddInput(val, "campaign", &campaign_file, "campaign file (YAML)")->required();
  val->callback([&] { exit_code = CmdValidate(campaign_file); });

#ifdef GAITPROOF_HAVE_REPORT
  gp::ReportHooks hooks;
  hooks.replay_trace = [](const std::string& db, std::int64_t index) {
    gp::Trace t;
    gp::ReplayStoredEpisode(db, index, &t, nullptr);
    return t;
  };
  hooks.write_replay_pages = [](const std::string& db, const std::vector<std::int64_t>& episodes,
                                const std::string& dir, const std::string& against) {
    return gp::WriteReplayPages(db, episodes, dir, against, gp::ReplayStoredEpisode);
  };
#ifdef GAITPROOF_HAVE_ANALYSIS
  hooks.until_decided = gp::CmdCertifyUntilDecided;
#endif
  gp::RegisterReportCommands(app, hooks, exit_code);
#endif
#ifdef GAITPROOF_HAVE_ANALYSIS
  gp::RegisterAnalysisCommands(app, exit_code);
#endif
  gp::RegisterStlCommands(app, exit_code);

  return args;
}

int Main(int argc, char** argv) {
  // A file size limit (ulimit -f) makes a write fail with EFBIG, reported with the file's name
  // and exit 3, instead of killing the process silently; what was committed stays.
  signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"gaitproof: closed-loop verification of biped walking controllers"};
  int exit_code = kExitOk;
  const std::shared_ptr<void> args = RegisterAllCommands(app, exit_code);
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

}  // namespace gaitproof::cli
