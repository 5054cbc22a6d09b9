#include "cli/analysis_commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/envelope.h"
#ifdef GAITPROOF_HAVE_FALSIFY
#include "analysis/falsify.h"
#endif
#include "report/envelope_report.h"
#include "report/falsify_report.h"
#include "store/store.h"

namespace gaitproof {

namespace {

struct EnvelopeArgs {
  std::string campaign;
  std::string out;
  EnvelopeOptions options;
  double duration_s{0.0};
  bool quiet{false};
};

int CmdEnvelope(const EnvelopeArgs& a) {
  const Campaign c = LoadCampaign(a.campaign);
  EnvelopeOptions o = a.options;
  if (a.out.empty()) throw InputError("envelope: --out: expected an output folder");
  o.out_dir = a.out;
  if (a.duration_s != 0.0) o.duration_s = a.duration_s;
  o.progress = !a.quiet;
  // Options are checked before anything is created.
  EnvelopeCampaign(c, o, nullptr);
  if (std::filesystem::exists(std::filesystem::path(a.out) / "results.db"))
    throw InputError(a.out + "/results.db: results database already exists; give a new --out folder");
  const EnvelopeResult r = RunEnvelope(c, o);
  const std::string html = WriteEnvelopeReport(*ResultStore::Open(r.db_path, true), a.out);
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
  std::printf("%s: envelope of %zu cells (%d directions x %d phases), %lld episodes (%.2f per cell), %.1f s wall\n",
              c.name.c_str(), r.cells.size(), o.directions, o.phases, static_cast<long long>(r.episodes),
              static_cast<double>(r.episodes) / static_cast<double>(r.cells.size()), r.wall_time_s);
  if (weak)
    std::printf("weakest cell: direction %.1f deg, phase %.3f: survived %.4f N·s\n", weak->direction_deg, weak->phase,
                weak->impulse_max_Ns);
  std::printf("non-monotone cells: %lld\n", static_cast<long long>(nonmono));
  std::printf("wrote %s\nwrote %s\nwrote %s\nresults: %s\n", r.csv_path.c_str(), r.json_path.c_str(), html.c_str(),
              r.db_path.c_str());
  return 0;
}

#ifdef GAITPROOF_HAVE_FALSIFY
struct FalsifyArgs {
  std::string campaign;
  std::string out;
  FalsifyOptions options;
  bool quiet{false};
};

int CmdFalsify(const FalsifyArgs& a) {
  const Campaign c = LoadCampaign(a.campaign);
  FalsifyOptions o = a.options;
  if (a.out.empty()) throw InputError("falsify: --out: expected an output folder");
  o.out_dir = a.out;
  o.progress = !a.quiet;
  CheckFalsifyOptions(c, o);
  if (std::filesystem::exists(std::filesystem::path(a.out) / "results.db"))
    throw InputError(a.out + "/results.db: results database already exists; give a new --out folder");
  const FalsifyResult r = RunFalsify(c, o);
  std::printf("%s: falsify %s with %s (seed %llu), %zu dimensions: %lld episodes, ", c.name.c_str(), o.requirement.c_str(),
              o.optimizer.c_str(), static_cast<unsigned long long>(o.seed), r.dimensions, static_cast<long long>(r.episodes));
  if (r.first_falsified >= 0) {
    std::printf("falsified at episode %lld (best robustness %.4g)\n", static_cast<long long>(r.first_falsified), r.best_robustness);
    if (o.minimise_impulse) std::printf("smallest-impulse falsifier: row %lld, %.4f N·s in total\n",
                                        static_cast<long long>(r.smallest_impulse_row), r.best_impulse_Ns);
    std::printf("replay: gaitproof replay %s --episode %lld --trace falsifier.csv\n", r.db_path.c_str(),
                static_cast<long long>(o.minimise_impulse ? r.smallest_impulse_row : r.best_row));
  } else {
    std::printf("not falsified (best robustness %.4g)\n", r.best_robustness);
  }
  const std::string html = WriteFalsifyReport(*ResultStore::Open(r.db_path, true), a.out);
  std::printf("wrote %s\nwrote %s\nresults: %s\n", r.json_path.c_str(), html.c_str(), r.db_path.c_str());
  return 0;
}
#endif

}  // namespace

void RegisterAnalysisCommands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EnvelopeArgs>();
  auto* env = app.add_subcommand("envelope", "push-recovery envelope: the largest impulse survived per push direction and step phase");
  env->add_option("campaign", args->campaign, "campaign file")->required();
  env->add_option("--out", args->out, "output folder (results.db, envelope.csv, envelope.json, envelope.html)")->required();
  env->add_option("--directions", args->options.directions, "push directions over 360 degrees (default 24)");
  env->add_option("--phases", args->options.phases, "step phases in [0, 1) (default 4)");
  env->add_option("--resolution", args->options.resolution_Ns, "impulse resolution in N·s (default 0.01)");
  env->add_option("--max-impulse", args->options.max_impulse_Ns, "largest impulse searched in N·s (default: mass x 1 m/s)");
  env->add_option("--duration", args->duration_s, "push length in s (default: the campaign push's, when fixed)");
  env->add_option("--threads", args->options.threads, "worker threads (default: all cores)");
  env->add_flag("--quiet", args->quiet, "no progress on stderr");
  env->callback([args, &exit_code] { exit_code = CmdEnvelope(*args); });
#ifdef GAITPROOF_HAVE_FALSIFY
  auto fa = std::make_shared<FalsifyArgs>();
  auto* fal = app.add_subcommand("falsify", "search the campaign's fault box for a scenario that violates a requirement");
  fal->add_option("campaign", fa->campaign, "campaign file")->required();
  fal->add_option("--requirement", fa->options.requirement, "requirement id to violate (e.g. FALL-01)")->required();
  fal->add_option("--budget", fa->options.budget, "episodes at most (default 200)");
  fal->add_option("--out", fa->out, "output folder (results.db, falsify.json)")->required();
  fal->add_option("--optimizer", fa->options.optimizer, "cmaes (pagmo 2) or random (default cmaes)");
  fal->add_option("--seed", fa->options.seed, "seed of the search (default 0)");
  fal->add_flag("--minimise-impulse", fa->options.minimise_impulse, "after the first falsifier, search for the one of smallest total impulse");
  fal->add_flag("--search-timing", fa->options.search_timing, "also search each push's start phase in its step (beyond the campaign's distribution)");
  fal->add_option("--threads", fa->options.threads, "worker threads (default: all cores)");
  fal->add_flag("--quiet", fa->quiet, "no progress on stderr");
  fal->callback([fa, &exit_code] { exit_code = CmdFalsify(*fa); });
#endif
}

}  // namespace gaitproof
