#include "cli/analysis_commands.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include "analysis/envelope.h"
#ifdef GAITPROOF_HAVE_FALSIFY
#include "analysis/falsify.h"
#endif
#ifdef GAITPROOF_HAVE_ESTIMATE
#include "analysis/estimate.h"
#include "analysis/sensitivity.h"
#include "analysis/until_decided.h"
#include "report/estimate_report.h"
#include "report/sensitivity_report.h"
#endif
#include "cli/options.h"
#include "cli/process.h"
#include "core/files.h"
#include "core/quote.h"
#include "report/envelope_report.h"
#include "report/falsify_report.h"
#include "store/folder_lock.h"
#include "store/store.h"
#ifdef GAITPROOF_HAVE_MPI
#include <mpi.h>

#include "cli/mpi_batches.h"
#endif

namespace gaitproof {

namespace {

namespace fs = std::filesystem;

constexpr int kExitInput = 2;
constexpr int kExitRuntime = 3;
constexpr int kExitInterrupted = 130;

/// How a search runs: in this process, or as rank 0 of an MPI job spreading its batches.
struct SearchContext {
  BatchExecutor executor;
  int ranks{1};
  int threads{0};
};

/// Runs `search` (a search's command body, given where its batches run) in this process, or
/// under mpirun as rank 0 with the other ranks running the batches they are sent. Options are
/// checked by the caller before this, on every rank alike, so a refusal needs no messages.
int InSearchJob(int threads, const std::function<int(const SearchContext&)>& search) {
  SearchContext ctx;
  ctx.threads = threads;
  const int world = cli::MpiWorldSizeFromEnv();
  if (world <= 1) return search(ctx);
#ifndef GAITPROOF_HAVE_MPI
  throw InputError("launched as one of " + std::to_string(world) +
                   " MPI processes, but this gaitproof was built without MPI: every process would run the whole "
                   "search (rebuild with libopenmpi-dev)");
#else
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ctx.ranks);
  if (threads == 0) {
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    ctx.threads = std::max(1, hw / cli::LocalProcessesFromEnv());
  }
  cli::InstallStopHandlers();  // the job's signals reach every rank; rank 0 decides when to stop
  if (rank != 0) {
    int code = kExitRuntime;
    try {
      code = cli::MpiBatchWorker(ctx.threads);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rank %d: runtime failure: %s\n", rank, e.what());
    }
    MPI_Finalize();
    return code;
  }
  auto batches = std::make_shared<cli::MpiBatches>();
  ctx.executor = [batches](const Campaign& c, const std::vector<EpisodeRequest>& q, const BatchRunner& local) {
    return batches->Run(c, q, local);
  };
  int code = kExitRuntime;
  try {
    code = search(ctx);
  } catch (const InputError&) {
    batches->Finish(kExitInput);
    MPI_Finalize();
    throw;
  } catch (...) {
    batches->Finish(kExitRuntime);
    MPI_Finalize();
    throw;
  }
  batches->Finish(code);
  MPI_Finalize();
  return code;
#endif
}

/// The output folder of a search, held for its whole run: refused when it holds a database
/// already (unless resuming), locked against a second writer (store/folder_lock.h). A search
/// refused as bad input removes what it created.
class SearchFolder {
 public:
  SearchFolder(const std::string& dir, bool resume) : dir_(dir), db_((fs::path(dir) / "results.db").string()) {
    std::error_code ec;
    const fs::file_status st = fs::status(dir, ec);
    if (fs::exists(st) && !fs::is_directory(st))
      throw InputError("--out " + dir + ": exists and is not a folder (expected an output folder)");
    if (!resume && fs::exists(db_))
      throw InputError(db_ + ": results database already exists; give a new --out folder, or continue it with --resume");
    made_ = fs::create_directories(dir, ec);
    if (ec) throw InputError("--out " + dir + ": cannot create the output folder: " + ec.message());
    try {
      lock_.emplace(FolderLock::Acquire(db_));
      if (!resume && fs::exists(db_))
        throw InputError(db_ + ": results database already exists; give a new --out folder, or continue it with --resume");
      existed_ = fs::exists(db_);
    } catch (...) {
      if (lock_) lock_->ReleaseAndRemove();
      if (made_) fs::remove(dir, ec);
      throw;
    }
  }
  ~SearchFolder() {
    if (lock_) lock_->ReleaseAndRemove();
  }
  /// Removes the database (when this search created it), the lock and the folder (when this
  /// search made it and it is empty).
  void Undo() {
    std::error_code ec;
    if (!existed_)
      for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(db_ + suffix, ec);
    if (lock_) lock_->ReleaseAndRemove();
    lock_.reset();
    if (made_) fs::remove(dir_, ec);
  }
  const std::string& db() const { return db_; }

 private:
  std::string dir_, db_;
  bool made_{false}, existed_{false};
  std::optional<FolderLock> lock_;
};

/// Runs `body` in the folder; bad input found while running undoes what was created.
template <class Body>
auto InFolder(SearchFolder& folder, Body body) {
  try {
    return body();
  } catch (const InputError&) {
    folder.Undo();
    throw;
  }
}

void PrintInterrupted(const std::string& db, std::int64_t episodes, int ranks, const std::string& resume_cmd) {
  std::fprintf(stderr, "interrupted: %lld episodes stored in %s; continue with:\n  %s%s\n",
               static_cast<long long>(episodes), db.c_str(),
               ranks > 1 ? ("mpirun -np " + std::to_string(ranks) + " ").c_str() : "", resume_cmd.c_str());
}

/// " NAME V" with V in the fewest digits that read back as v.
std::string Arg(const char* name, double v) {
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return std::string(" ") + name + " " + buf;
}

/// What every analysis command reads from its command line: the campaign, the analysis's
/// options (their `run` from the shared flags, AddRunFlags) and --quiet.
template <class Options>
struct AnalysisArgs {
  std::string campaign;
  Options options;
  bool quiet{false};
  const std::string& out() const { return options.run.out_dir; }
};

/// The flags every analysis command has, into its options' AnalysisRun (analysis/run_options.h).
/// `what` names what --resume continues.
void AddRunFlags(CLI::App* cmd, AnalysisRun* run, bool* quiet, const std::string& out_help, const std::string& what) {
  cli::AddOutput(cmd, "--out", &run->out_dir, out_help)->required();
  cli::AddThreads(cmd, &run->threads, "worker threads (default: all cores)");
  cmd->add_flag("--resume", run->resume, "continue the " + what + " stored in --out (start it if absent)");
  // Not listed: stop as if interrupted once this many episodes are stored (tests of --resume).
  cli::AddInteger(cmd, "--stop-after-episodes", &run->stop_after_episodes, 0, cli::kMaxEpisodes, "")->group("");
  cmd->add_flag("--quiet", *quiet, "no progress on stderr");
}

/// The run of an analysis as the command line sets it: progress unless --quiet, stopped by
/// SIGINT/SIGTERM.
template <class Options>
Options WithCommandRun(const AnalysisArgs<Options>& a) {
  Options o = a.options;
  o.run.progress = !a.quiet;
  o.run.stop = &cli::StopFlag();
  return o;
}

struct EnvelopeArgs : AnalysisArgs<EnvelopeOptions> {
  double duration_s{0.0};
  CLI::Option* max_impulse{nullptr};
  CLI::Option* duration{nullptr};
};

std::string EnvelopeResumeCommand(const EnvelopeArgs& a) {
  std::string cmd = "gaitproof envelope " + a.campaign + " --out " + a.out() + " --directions " +
                    std::to_string(a.options.directions) + " --phases " + std::to_string(a.options.phases) +
                    Arg("--resolution", a.options.resolution_Ns);
  if (a.max_impulse->count() > 0) cmd += Arg("--max-impulse", a.options.max_impulse_Ns);
  if (a.duration->count() > 0) cmd += Arg("--duration", a.duration_s);
  if (a.options.run.threads > 0) cmd += " --threads " + std::to_string(a.options.run.threads);
  return cmd + " --resume";
}

/// The campaign a search or an estimate explores: one fault distribution, so not a sweep.
Campaign LoadSearchCampaign(const std::string& file, const char* command) {
  Campaign c = LoadCampaign(file);
  if (!c.sweep.empty())
    throw InputError(file + ": key 'sweep': " + command +
                     " explores one campaign's fault box; a sweep is run with 'gaitproof run' (drop the sweep, or "
                     "set the parameter to the point to explore)");
  return c;
}

int CmdEnvelope(const EnvelopeArgs& a) {
  const Campaign c = LoadSearchCampaign(a.campaign, "envelope");
  EnvelopeOptions o = WithCommandRun(a);
  if (a.out().empty()) throw InputError("envelope: --out: expected an output folder");
  if (a.max_impulse->count() > 0 && !(o.max_impulse_Ns > 0.0))
    throw InputError("envelope: --max-impulse: expected an impulse > 0 N·s");
  if (a.duration->count() > 0 && !(a.duration_s > 0.0))
    throw InputError("envelope: --duration: expected a pulse length > 0 s");
  if (a.duration->count() > 0) o.duration_s = a.duration_s;
  // Options are checked before anything is created.
  EnvelopeCampaign(c, o, nullptr);
  return InSearchJob(o.run.threads, [&](const SearchContext& ctx) {
    SearchFolder folder(o.run.out_dir, o.run.resume);
    o.run.threads = ctx.threads;
    o.run.executor = ctx.executor;
    if (ctx.ranks == 1) cli::InstallStopHandlers();
    const EnvelopeResult r = InFolder(folder, [&] { return RunEnvelope(c, o); });
    if (r.interrupted) {
      PrintInterrupted(r.db_path, r.episodes, ctx.ranks, EnvelopeResumeCommand(a));
      return kExitInterrupted;
    }
    std::string replay_pages;
    const std::string html = WriteEnvelopeReport(*ResultStore::Open(r.db_path, true), a.out(), &replay_pages);
    std::int64_t nonmono = 0;
    double weakest = r.max_impulse_Ns;
    const EnvelopeCell* weak = nullptr;
    for (const auto& cell : r.cells) {
      nonmono += cell.monotone ? 0 : 1;
      if (cell.impulse_max_Ns < weakest || !weak) {
        weakest = cell.impulse_max_Ns;
        weak = &cell;
      }
    }
    std::printf("%s: envelope of %zu cells (%d directions x %d phases), %lld episodes (%.2f per cell), %.1f s wall%s\n",
                c.name.c_str(), r.cells.size(), o.directions, o.phases, static_cast<long long>(r.episodes),
                static_cast<double>(r.episodes) / static_cast<double>(r.cells.size()), r.wall_time_s,
                ctx.ranks > 1 ? (", " + std::to_string(ctx.ranks) + " MPI ranks").c_str() : "");
    if (r.resumed_episodes > 0)
      std::printf("resumed: %lld episodes read from the database, %lld run now\n",
                  static_cast<long long>(r.resumed_episodes), static_cast<long long>(r.episodes - r.resumed_episodes));
    if (weak)
      std::printf("weakest cell: direction %.1f deg, phase %.3f: survived %.4f N·s\n", weak->direction_deg, weak->phase,
                  weak->impulse_max_Ns);
    std::printf("non-monotone cells: %lld\n", static_cast<long long>(nonmono));
    std::printf("wrote %s\nwrote %s\nwrote %s\nresults: %s\n", r.csv_path.c_str(), r.json_path.c_str(), html.c_str(),
                r.db_path.c_str());
    if (!replay_pages.empty()) std::printf("replay pages (linked from envelope.html): %s\n", replay_pages.c_str());
    return 0;
  });
}

#ifdef GAITPROOF_HAVE_FALSIFY
using FalsifyArgs = AnalysisArgs<FalsifyOptions>;

std::string FalsifyResumeCommand(const FalsifyArgs& a) {
  const FalsifyOptions& o = a.options;
  std::string cmd = "gaitproof falsify " + a.campaign + " --requirement " + o.requirement + " --budget " +
                    std::to_string(o.budget) + " --out " + a.out() + " --optimizer " + o.optimizer + " --seed " +
                    std::to_string(o.seed);
  if (o.minimise_impulse) cmd += " --minimise-impulse";
  if (o.search_timing) cmd += " --search-timing";
  if (o.run.threads > 0) cmd += " --threads " + std::to_string(o.run.threads);
  return cmd + " --resume";
}

int CmdFalsify(const FalsifyArgs& a) {
  const Campaign c = LoadSearchCampaign(a.campaign, "falsify");
  FalsifyOptions o = WithCommandRun(a);
  if (a.out().empty()) throw InputError("falsify: --out: expected an output folder");
  CheckFalsifyOptions(c, o);
  return InSearchJob(o.run.threads, [&](const SearchContext& ctx) {
    SearchFolder folder(o.run.out_dir, o.run.resume);
    o.run.threads = ctx.threads;
    o.run.executor = ctx.executor;
    if (ctx.ranks == 1) cli::InstallStopHandlers();
    const FalsifyResult r = InFolder(folder, [&] { return RunFalsify(c, o); });
    if (r.interrupted) {
      PrintInterrupted(r.db_path, r.episodes, ctx.ranks, FalsifyResumeCommand(a));
      return kExitInterrupted;
    }
    std::printf("%s: falsify %s with %s (seed %llu), %zu dimensions: %lld episodes, ", c.name.c_str(),
                o.requirement.c_str(), o.optimizer.c_str(), static_cast<unsigned long long>(o.seed), r.dimensions,
                static_cast<long long>(r.episodes));
    if (r.first_falsified >= 0) {
      std::printf("falsified at episode %lld (best robustness %.4g)\n", static_cast<long long>(r.first_falsified),
                  r.best_robustness);
      if (o.minimise_impulse)
        std::printf("smallest-impulse falsifier: row %lld, %.4f N·s in total\n",
                    static_cast<long long>(r.smallest_impulse_row), r.best_impulse_Ns);
      std::printf("replay: gaitproof replay %s --episode %lld --trace falsifier.csv\n", r.db_path.c_str(),
                  static_cast<long long>(o.minimise_impulse ? r.smallest_impulse_row : r.best_row));
    } else {
      std::printf("not falsified (best robustness %.4g)\n", r.best_robustness);
    }
    if (r.resumed_episodes > 0)
      std::printf("resumed: %lld episodes read from the database, %lld run now\n",
                  static_cast<long long>(r.resumed_episodes), static_cast<long long>(r.episodes - r.resumed_episodes));
    const std::string html = WriteFalsifyReport(*ResultStore::Open(r.db_path, true), a.out());
    std::printf("wrote %s\nwrote %s\nresults: %s\n", r.json_path.c_str(), html.c_str(), r.db_path.c_str());
    return 0;
  });
}
#endif

#ifdef GAITPROOF_HAVE_ESTIMATE
using EstimateArgs = AnalysisArgs<EstimateOptions>;

std::string EstimateResumeCommand(const EstimateArgs& a) {
  const RareEventSettings& s = a.options.settings;
  std::string cmd = "gaitproof estimate " + a.campaign + " --requirement " + a.options.requirement + " --method " +
                    s.method + " --budget " + std::to_string(s.budget) + " --per-level " + std::to_string(s.per_level) +
                    Arg("--p0", s.p0) + " --seed " + std::to_string(s.seed) + " --out " + a.out();
  if (a.options.run.threads > 0) cmd += " --threads " + std::to_string(a.options.run.threads);
  return cmd + " --resume";
}

int CmdEstimate(const EstimateArgs& a) {
  const Campaign c = LoadSearchCampaign(a.campaign, "estimate");
  EstimateOptions o = WithCommandRun(a);
  if (a.out().empty()) throw InputError("estimate: --out: expected an output folder");
  CheckEstimateOptions(c, o);
  return InSearchJob(o.run.threads, [&](const SearchContext& ctx) {
    SearchFolder folder(o.run.out_dir, o.run.resume);
    o.run.threads = ctx.threads;
    o.run.executor = ctx.executor;
    if (ctx.ranks == 1) cli::InstallStopHandlers();
    const EstimateResult r = InFolder(folder, [&] { return RunEstimate(c, o); });
    if (r.interrupted) {
      PrintInterrupted(r.db_path, r.stored, ctx.ranks, EstimateResumeCommand(a));
      return kExitInterrupted;
    }
    if (r.resumed_episodes > 0 && !a.quiet)
      std::fprintf(stderr, "resumed: %lld episodes served from %s\n", static_cast<long long>(r.resumed_episodes),
                   r.db_path.c_str());
    const RareEventEstimate& e = r.estimate;
    std::printf("%s: estimate of P(%s fails) by %s (seed %llu), %zu dimensions: %lld episodes, %lld in the failure domain\n",
                c.name.c_str(), o.requirement.c_str(), e.method.c_str(), static_cast<unsigned long long>(o.settings.seed),
                r.dims.size(), static_cast<long long>(e.evaluations), static_cast<long long>(e.failures));
    if (e.converged) {
      std::printf("p = %.4g, CoV %.3g, %.0f %% interval [%.4g, %.4g] (%s)\n", e.probability, e.cov, 100.0 * e.confidence,
                  e.lo, e.hi, e.interval.c_str());
      if (std::isfinite(e.mc_equivalent_correlated))
        std::printf("plain Monte Carlo would need %.4g episodes for the same CoV (%.4g for the interval's CoV, levels "
                    "fully correlated); this is an estimate, not a certificate\n",
                    e.mc_equivalent, e.mc_equivalent_correlated);
      else
        std::printf("plain Monte Carlo would need %.4g episodes for the same CoV; this is an estimate, not a certificate\n",
                    e.mc_equivalent);
      if (!e.note.empty()) std::printf("WARNING: %s\n", e.note.c_str());
    } else {
      std::printf("no estimate: %s\n", e.note.c_str());
    }
    const std::string html = WriteEstimateReport(*ResultStore::Open(r.db_path, true), a.out());
    std::printf("wrote %s\nwrote %s\nresults: %s\n", r.json_path.c_str(), html.c_str(), r.db_path.c_str());
    return e.converged ? 0 : kExitRuntime;
  });
}

using SensitivityArgs = AnalysisArgs<SensitivityOptions>;

std::string SensitivityResumeCommand(const SensitivityArgs& a) {
  const SobolSettings& s = a.options.settings;
  std::string cmd = "gaitproof sensitivity " + a.campaign + " --out " + a.out() + " --size " + std::to_string(s.size) +
                    " --seed " + std::to_string(s.seed) + " --requirement " + a.options.requirement + " --estimator " +
                    s.estimator + " --bootstrap " + std::to_string(s.bootstrap) + Arg("--confidence", s.confidence);
  if (a.options.run.threads > 0) cmd += " --threads " + std::to_string(a.options.run.threads);
  return cmd + " --resume";
}

int CmdSensitivity(const SensitivityArgs& a) {
  const Campaign c = LoadCampaign(a.campaign);
  SensitivityOptions o = WithCommandRun(a);
  if (a.out().empty()) throw InputError("sensitivity: --out: expected an output folder");
  const int world = cli::MpiWorldSizeFromEnv();
  if (world > 1)
    throw InputError("sensitivity: launched as one of " + std::to_string(world) +
                     " MPI processes: a sensitivity analysis runs in one process (on all its cores, --threads)");
  CheckSensitivityOptions(c, o);
  SearchFolder folder(o.run.out_dir, o.run.resume);
  cli::InstallStopHandlers();
  const SensitivityResult r = [&] {
    // The indices' bootstrap runs inside OpenTURNS: a stop signal there ends the process
    // within the watchdog's bound (every episode is stored by then).
    cli::StopWatchdog watchdog;
    return InFolder(folder, [&] { return RunSensitivity(c, o); });
  }();
  if (r.interrupted) {
    PrintInterrupted(r.db_path, r.episodes, 1, SensitivityResumeCommand(a));
    return kExitInterrupted;
  }
  if (r.resumed_episodes > 0 && !a.quiet)
    std::fprintf(stderr, "resumed: %lld episodes served from %s\n", static_cast<long long>(r.resumed_episodes),
                 r.db_path.c_str());
  std::printf("%s: Sobol' indices (%s, N = %lld, seed %llu) of %s over %zu inputs: %lld episodes, %lld failed, %.1f s wall\n",
              c.name.c_str(), o.settings.estimator.c_str(), static_cast<long long>(o.settings.size),
              static_cast<unsigned long long>(o.settings.seed),
              o.requirement == "any" ? "any requirement" : o.requirement.c_str(), r.inputs.size(),
              static_cast<long long>(r.episodes), static_cast<long long>(r.failures), r.wall_time_s);
  for (const SobolOutput& out : r.outputs) {
    if (!out.defined) {
      std::printf("%s: no indices: %s\n", out.name.c_str(), out.note.c_str());
      continue;
    }
    std::printf("%s (mean %.4g, variance %.4g): first-order and total index, %.0f %% bootstrap intervals\n", out.name.c_str(),
                out.mean, out.variance, 100.0 * o.settings.confidence);
    for (std::size_t k = 0; k < out.inputs.size(); ++k) {
      const SobolIndex& x = out.inputs[k];
      std::printf("  %-28s S %7.3f [%7.3f, %7.3f]   ST %7.3f [%7.3f, %7.3f]\n", r.inputs[k].c_str(), x.first, x.first_lo,
                  x.first_hi, x.total, x.total_lo, x.total_hi);
    }
    if (!out.note.empty()) std::printf("  note: %s\n", out.note.c_str());
  }
  const std::string html = WriteSensitivityReport(*ResultStore::Open(r.db_path, true), a.out());
  std::printf("wrote %s\nwrote %s\nresults: %s\n", r.json_path.c_str(), html.c_str(), r.db_path.c_str());
  return 0;
}
#endif

struct CompareArgs {
  std::string a, b, out;
  std::vector<std::string> labels;
};

/// An envelope.json read back is at most this large (24 x 4 cells take about 40 kB; the
/// largest grid, 3600 x 1000 cells, would not be compared in a browser anyway).
constexpr std::uintmax_t kMaxEnvelopeJsonBytes = 256u << 20;

/// A cell value read back: a finite number, >= 0 where `non_negative`. A hand-edited file is
/// refused naming the cell and the key.
void CheckCellNumber(const nlohmann::json& cell, const char* key, bool non_negative, bool optional,
                     const std::string& where) {
  if (!cell.contains(key)) {
    if (optional) return;
    throw InputError(where + "." + key + ": missing (expected a number)");
  }
  const nlohmann::json& v = cell[key];
  if (optional && v.is_null()) return;
  if (!v.is_number() || !std::isfinite(v.get<double>()) || (non_negative && v.get<double>() < 0.0))
    throw InputError(where + "." + key + ": expected a finite number" + (non_negative ? " >= 0" : "") + ", got " +
                     QuoteInput(v.dump()));
}

void CheckEnvelopeCells(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object() || !j.contains("cells") || !j["cells"].is_array())
    throw InputError(path + ": not an envelope record (expected the envelope.json that gaitproof envelope writes)");
  if (!j.contains("max_impulse_Ns") || !j["max_impulse_Ns"].is_number() || !(j["max_impulse_Ns"].get<double>() > 0.0) ||
      !std::isfinite(j["max_impulse_Ns"].get<double>()))
    throw InputError(path + ": key 'max_impulse_Ns': expected a finite number > 0");
  const auto& cells = j["cells"];
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string where = path + ": cells[" + std::to_string(i) + "]";
    if (!cells[i].is_object()) throw InputError(where + ": expected an object");
    CheckCellNumber(cells[i], "direction_deg", false, false, where);
    CheckCellNumber(cells[i], "phase", true, false, where);
    CheckCellNumber(cells[i], "impulse_max_Ns", true, false, where);
    CheckCellNumber(cells[i], "impulse_fail_Ns", true, true, where);
    // A survived impulse lies inside the search's range [0, max_impulse_Ns].
    const double survived = cells[i]["impulse_max_Ns"].get<double>();
    if (survived > j["max_impulse_Ns"].get<double>() * (1.0 + 1e-9))
      throw InputError(where + ".impulse_max_Ns: " + QuoteInput(cells[i]["impulse_max_Ns"].dump()) +
                       " is beyond the search's max_impulse_Ns " + QuoteInput(j["max_impulse_Ns"].dump()));
  }
}

nlohmann::json ReadEnvelopeJson(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such envelope file (expected DIR/envelope.json)");
  if (fs::file_size(path, ec) > kMaxEnvelopeJsonBytes)
    throw InputError(path + ": larger than " + std::to_string(kMaxEnvelopeJsonBytes) + " bytes (expected an envelope.json)");
  std::ifstream f(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON (" + std::string(e.what()).substr(0, 200) + ")");
  }
  CheckEnvelopeCells(j, path);
  return j;
}

int CmdEnvelopeCompare(const CompareArgs& a) {
  if (!a.labels.empty() && a.labels.size() != 2)
    throw InputError("envelope-compare: --labels: expected two names (A,B), got " + std::to_string(a.labels.size()));
  for (const auto& l : a.labels)
    if (l.empty() || l.find_first_of(",\n\"<>&") != std::string::npos)
      throw InputError("envelope-compare: --labels: expected plain names, got '" + l + "'");
  auto label = [](const std::string& path) {
    const std::string dir = fs::absolute(path).parent_path().filename().string();
    return dir.empty() ? std::string("envelope") : dir;
  };
  const std::string la = a.labels.empty() ? label(a.a) : a.labels[0];
  const std::string lb = a.labels.empty() ? label(a.b) : a.labels[1];
  if (a.out.empty()) throw InputError("envelope-compare: --out: expected an output folder");
  const EnvelopeComparison cmp = CompareEnvelopes(ReadEnvelopeJson(a.a), la, a.a, ReadEnvelopeJson(a.b), lb, a.b);
  fs::create_directories(a.out);
  const std::string html = (fs::path(a.out) / "envelope_compare.html").string();
  const std::string csv = (fs::path(a.out) / "envelope_compare.csv").string();
  WriteFileAtomically(csv, cmp.csv);
  WriteFileAtomically(html, cmp.html);
  std::printf("%zu common cells; %s / %s impulse survived: median ratio %.3g\nwrote %s\nwrote %s\n", cmp.common_cells,
              lb.c_str(), la.c_str(), cmp.median_ratio, csv.c_str(), html.c_str());
  return 0;
}

}  // namespace

void RegisterAnalysisCommands(CLI::App& app, int& exit_code) {
  const char* footer =
      "Exit codes: 0 done, 2 bad input (nothing written), 3 runtime failure, 130 interrupted by SIGINT/SIGTERM\n"
      "(the batch in flight finishes and is stored; the resume command is printed). --resume continues a\n"
      "search killed at any moment (SIGKILL included) with the options it was started with: the stored\n"
      "episodes are read back, none runs twice, and the outputs equal an uninterrupted search's. Under\n"
      "`mpirun -np R` rank 0 runs the search and writes every output; each batch is spread over the R ranks.";
  auto args = std::make_shared<EnvelopeArgs>();
  auto* env = app.add_subcommand("envelope", "push-recovery envelope: the largest impulse survived per push direction and step phase");
  env->footer(footer);
  cli::AddInput(env, "campaign", &args->campaign, "campaign file")->required();
  AddRunFlags(env, &args->options.run, &args->quiet, "output folder (results.db, envelope.csv, envelope.json, envelope.html)",
              "search");
  cli::AddInteger(env, "--directions", &args->options.directions, 1, cli::kMaxDirections,
                  "push directions over 360 degrees (default 24)");
  cli::AddInteger(env, "--phases", &args->options.phases, 1, cli::kMaxPhases, "step phases in [0, 1) (default 4)");
  cli::AddReal(env, "--resolution", &args->options.resolution_Ns, 0.0, cli::kMaxImpulseNs,
               "impulse resolution in N·s (default 0.01)", true);
  args->max_impulse = cli::AddReal(env, "--max-impulse", &args->options.max_impulse_Ns, 0.0, cli::kMaxImpulseNs,
                                   "largest impulse searched in N·s (default: mass x 1 m/s)", true);
  args->duration = cli::AddReal(env, "--duration", &args->duration_s, 0.0, cli::kMaxPulseS,
                                "push length in s (default: the campaign push's, when fixed)", true);
  env->callback([args, &exit_code] { exit_code = CmdEnvelope(*args); });
  auto ca = std::make_shared<CompareArgs>();
  auto* cmp = app.add_subcommand("envelope-compare", "two envelopes side by side: polar figures overlaid per phase, ratios per cell");
  cli::AddInput(cmp, "a", &ca->a, "the first envelope (DIR/envelope.json)")->required();
  cli::AddInput(cmp, "b", &ca->b, "the second envelope (DIR/envelope.json)")->required();
  cli::AddOutput(cmp, "--out", &ca->out, "output folder (envelope_compare.html, envelope_compare.csv)")->required();
  cmp->add_option("--labels", ca->labels, "names of the two envelopes (default: their folders' names)")->delimiter(',');
  cmp->callback([ca, &exit_code] { exit_code = CmdEnvelopeCompare(*ca); });
#ifdef GAITPROOF_HAVE_FALSIFY
  auto fa = std::make_shared<FalsifyArgs>();
  auto* fal = app.add_subcommand("falsify", "search the campaign's fault box for a scenario that violates a requirement");
  fal->footer(footer);
  cli::AddInput(fal, "campaign", &fa->campaign, "campaign file")->required();
  cli::AddText(fal, "--requirement", &fa->options.requirement, "requirement id to violate (e.g. FALL-01)")->required();
  cli::AddInteger(fal, "--budget", &fa->options.budget, 1, cli::kMaxEpisodes, "episodes at most (default 200)");
  AddRunFlags(fal, &fa->options.run, &fa->quiet, "output folder (results.db, falsify.json)", "search");
  cli::AddText(fal, "--optimizer", &fa->options.optimizer, "cmaes or xnes (pagmo 2), or random (default cmaes)");
  cli::AddSeed(fal, &fa->options.seed, "seed of the search (default 0)");
  fal->add_flag("--minimise-impulse", fa->options.minimise_impulse, "after the first falsifier, search for the one of smallest total impulse");
  fal->add_flag("--search-timing", fa->options.search_timing, "also search each push's start phase in its step (beyond the campaign's distribution)");
  fal->callback([fa, &exit_code] { exit_code = CmdFalsify(*fa); });
#endif
#ifdef GAITPROOF_HAVE_ESTIMATE
  auto ea = std::make_shared<EstimateArgs>();
  auto* est = app.add_subcommand("estimate", "estimate a requirement's failure probability under the campaign's fault distributions");
  est->footer(
      "Methods: subset (subset simulation, OpenTURNS SubsetSampling), nais (non-parametric adaptive importance\n"
      "sampling, OpenTURNS NAIS), mc (plain Monte Carlo through the same path). Every episode is stored in\n"
      "DIR/results.db and replays. The result is an estimate with its interval, never a certificate: certify\n"
      "bounds the probability from a plain run. Exit codes: 0 done, 2 bad input (nothing written), 3 runtime\n"
      "failure or the budget ran out before an estimate, 130 interrupted (continue it with --resume and the\n"
      "same options: the stored episodes are served, not run again). Under `mpirun -np R` rank 0 runs\n"
      "the method and each batch is spread over the R ranks.");
  cli::AddInput(est, "campaign", &ea->campaign, "campaign file")->required();
  cli::AddText(est, "--requirement", &ea->options.requirement, "requirement id, or 'any' (the failure of any requirement)")
      ->required();
  cli::AddText(est, "--method", &ea->options.settings.method, "subset, nais or mc (default subset)");
  cli::AddInteger(est, "--budget", &ea->options.settings.budget, 1, cli::kMaxEpisodes, "episodes at most (default 10000)");
  cli::AddInteger(est, "--per-level", &ea->options.settings.per_level, 1, 1000000000,
                  "samples per subset level / NAIS iteration / MC batch (default 1000)");
  cli::AddReal(est, "--p0", &ea->options.settings.p0, 0.0, 1.0,
               "subset: conditional probability per level; nais: quantile level (default 0.1)", true);
  cli::AddSeed(est, &ea->options.settings.seed, "seed of the method (default 0)");
  AddRunFlags(est, &ea->options.run, &ea->quiet, "output folder (results.db, estimate.json, estimate.html)", "estimate");
  est->callback([ea, &exit_code] { exit_code = CmdEstimate(*ea); });
  auto sa = std::make_shared<SensitivityArgs>();
  auto* sen = app.add_subcommand("sensitivity", "Sobol' indices of the outcome with respect to the campaign's sweep axes and the episode's own draws");
  sen->footer(
      "Inputs: each sweep axis as a uniform range [min(values), max(values)], and the episode's own draws\n"
      "(an episode index whose random streams give its pushes). Outputs: the failure indicator and the worst\n"
      "margin (robustness) of --requirement. Design: OpenTURNS' pick-freeze SobolIndicesExperiment, N x (d + 3)\n"
      "episodes for d axes, every one stored in DIR/results.db and replayable (gaitproof replay DIR/results.db\n"
      "--episode K). Exit codes: 0 done, 2 bad input (nothing written), 3 runtime failure, 130 interrupted\n"
      "(continue it with --resume and the same options).\n"
      "docs/sensitivity.md says how to read the indices.");
  cli::AddInput(sen, "campaign", &sa->campaign, "campaign file with sweep: axes")->required();
  AddRunFlags(sen, &sa->options.run, &sa->quiet, "output folder (results.db, sensitivity.json, sensitivity.html)",
              "study");
  cli::AddInteger(sen, "--size", &sa->options.settings.size, 1, 1000000000,
                  "base sample size N of the pick-freeze design (default 1000)");
  cli::AddSeed(sen, &sa->options.settings.seed, "seed of the design and the bootstrap (default 0)");
  cli::AddText(sen, "--requirement", &sa->options.requirement,
               "requirement id, or 'any' (the failure of any requirement; default)");
  cli::AddText(sen, "--estimator", &sa->options.settings.estimator, "saltelli, jansen, martinez or mauntz (default saltelli)");
  cli::AddInteger(sen, "--bootstrap", &sa->options.settings.bootstrap, 1, cli::kMaxBootstrap,
                  "bootstrap resamples of the intervals (default 200)");
  cli::AddReal(sen, "--confidence", &sa->options.settings.confidence, 0.0, 1.0,
               "two-sided level of each interval (default 0.95)", true);
  sen->callback([sa, &exit_code] { exit_code = CmdSensitivity(*sa); });
#endif
}

int CmdCertifyUntilDecided(const ReportHooks::UntilDecided& a) {
  Campaign c = LoadCampaign(a.campaign_file);
  if (a.seed >= 0) c.seed = static_cast<std::uint64_t>(a.seed);
  UntilDecidedOptions o;
  o.look_episodes = a.look_episodes;
  o.max_episodes = a.max_episodes;
  o.run.threads = a.threads;
  o.run.out_dir = a.out_dir;
  o.run.resume = a.resume;
  o.run.progress = !a.quiet;
  o.run.stop = &cli::StopFlag();
  return InSearchJob(o.run.threads, [&](const SearchContext& ctx) {
    o.run.threads = ctx.threads;
    o.run.executor = ctx.executor;
    o.executor_batch = 64 * static_cast<std::int64_t>(ctx.ranks);
    if (ctx.ranks == 1) cli::InstallStopHandlers();
    std::filesystem::create_directories(a.out_dir);
    const FolderLock lock = FolderLock::Acquire((std::filesystem::path(a.out_dir) / "results.db").string());
    const UntilDecidedResult r = RunUntilDecided(c, o);
    const nlohmann::json j = CertificateJson(c, o, r);
    WriteFileAtomically((std::filesystem::path(a.out_dir) / "certificate.json").string(), j.dump(2) + "\n");
    if (a.json)
      std::printf("%s\n", j.dump(2).c_str());
    else
      std::printf("%s", CertificateTable(c, r).c_str());
    if (r.interrupted) {
      std::fprintf(stderr, "interrupted after %lld episodes; continue with the same command and --resume%s\n",
                   static_cast<long long>(r.episodes),
                   ctx.ranks > 1 ? (" under mpirun -np " + std::to_string(ctx.ranks)).c_str() : "");
      return kExitInterrupted;
    }
    return UntilDecidedExitCode(r);
  });
}

}  // namespace gaitproof
