#include "cli/analysis_commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis/envelope.h"
#include "report/envelope_report.h"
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
}

}  // namespace gaitproof
