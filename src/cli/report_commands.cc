#include "cli/report_commands.h"

#include <iostream>
#include <memory>

#include "cli/options.h"
#include "core/error.h"
#include "report/certify.h"
#include "report/compare.h"
#include "report/diff.h"
#include "report/history.h"
#include "report/report.h"

namespace gaitproof {

namespace {

/// `history append` and `history report`.
void RegisterHistoryCommands(CLI::App& app, const ReportHooks& hooks, int& exit_code) {
  auto* hist = app.add_subcommand("history", "the history of nightly runs across builds");
  hist->require_subcommand(1);
  auto append = std::make_shared<HistoryAppendOptions>();
  auto* ap = hist->add_subcommand("append", "record runs (one build) in a history database, created if absent");
  cli::AddOutput(ap, "history", &append->history_db, "history database (HISTORY.db)")->required();
  cli::AddInputs(ap, "results", &append->results, "results databases of this build")->required();
  ap->add_flag("--allow-incomplete", append->allow_incomplete, "record incomplete runs, saying so");
  ap->callback([append, &exit_code] { exit_code = RunHistoryAppend(*append, std::cout); });

  auto report = std::make_shared<HistoryReportOptions>();
  auto* rp = hist->add_subcommand("report", "write nightly.html and nightly.json; exit 1 when a latest build regressed");
  cli::AddInput(rp, "history", &report->history_db, "history database")->required();
  cli::AddOutput(rp, "--out", &report->out_dir, "output folder")->required();
  cli::AddReal(rp, "--alpha", &report->alpha, 1e-12, 0.999999,
               "family-wise significance level of a build's flag (Holm over its rows)")
      ->capture_default_str();
  rp->add_option("--builds", report->builds, "builds shown per campaign (all are analysed)")
      ->check(cli::IntegerIn(1, 1000000))
      ->capture_default_str();
  auto replay_pages = std::make_shared<bool>(false);
  rp->add_flag("--replay-pages", *replay_pages,
               "also write the replay pages nightly.html links (the latest build's newly failing episodes and "
               "failure ages, at most 20 per campaign) into OUT/replay/<campaign>/");
  rp->callback([report, replay_pages, write = hooks.write_replay_pages, &exit_code] {
    if (*replay_pages && write)
      report->write_replay_pages = [write](const ReplayLinks& links, const std::string& folder) {
        const std::size_t ok = write(links.db(), links.episodes(), folder, links.against());
        std::cout << "replay pages: " << links.episodes().size() << " in " << folder << " (" << ok
                  << " of them reproduce their database row)\n";
      };
    exit_code = RunHistoryReport(*report, std::cout);
  });
}

}  // namespace

void RegisterReportCommands(CLI::App& app, const ReportHooks& hooks, int& exit_code) {
  auto report = std::make_shared<ReportOptions>();
  auto* rep = app.add_subcommand(
      "report", "write report.html, summary.json, summary.md and junit.xml for a results database");
  cli::AddInput(rep, "db", &report->db_path, "results database (DIR/results.db)")->required();
  cli::AddOutput(rep, "--out", &report->out_dir, "output folder (default: the database's folder)");
  cli::AddOutput(rep, "--baseline", &report->baseline_file,
                 "also write a baseline JSON for `compare` (commit it under reports/baselines/)");
  rep->add_flag("--allow-incomplete", report->allow_incomplete,
               "report on a database that a run is still writing, or (with --baseline) an incomplete one");
  rep->callback([report, hooks, &exit_code] {
    TraceProvider provider;
    if (hooks.replay_trace) {
      const std::string db = report->db_path;
      const auto replay = hooks.replay_trace;
      provider = [db, replay](std::int64_t index) { return replay(db, index); };
    }
    RunReport(*report, provider, std::cout);
    exit_code = 0;
  });

  auto certify = std::make_shared<CertifyOptions>();
  auto* cer = app.add_subcommand(
      "certify", "one-sided Clopper-Pearson bounds per requirement against the spec: meets, fails or inconclusive; exit 0 certified, 1 a requirement shown to exceed its bound, 4 not yet decided");
  cli::AddInput(cer, "db", &certify->db_path, "results database (with --until-decided: the campaign file)")->required();
  auto until = std::make_shared<ReportHooks::UntilDecided>();
  auto* until_flag = cer->add_flag("--until-decided",
                                   "run the campaign given as CAMPAIGN.yaml in looks until every requirement is decided "
                                   "by an anytime-valid confidence sequence (docs/monitors.md §5.4), or --max-episodes");
  cli::AddOutput(cer, "--out", &until->out_dir, "with --until-decided: output folder (results.db, certificate.json)");
  cli::AddInteger(cer, "--look", &until->look_episodes, 1, 1000000000,
                  "with --until-decided: episodes between looks (default 100)");
  cli::AddInteger(cer, "--max-episodes", &until->max_episodes, 1, cli::kMaxEpisodes,
                  "with --until-decided: stop undecided here (default 100000)");
  cli::AddThreads(cer, &until->threads, "with --until-decided: worker threads (default: all cores)");
  cli::AddSeed(cer, &until->seed, "with --until-decided: override the campaign's seed");
  cer->add_flag("--resume", until->resume, "with --until-decided: continue the run stored in --out");
  cer->add_flag("--quiet", until->quiet, "with --until-decided: no progress lines");
  cli::AddInput(cer, "--spec", &certify->spec_file,
                  "requirement set (spec/requirements/*.yaml) instead of the one stored in the run");
  cer->add_flag("--json", certify->json, "print JSON instead of the table");
  cli::AddInputs(cer, "--estimate", &certify->estimates,
                  "an estimate.json of `gaitproof estimate` to show beside the verdict, labelled as an estimate "
                  "(repeatable; never changes the verdict)");
  cer->callback([certify, until, until_flag, hooks, &exit_code] {
    if (until_flag->count() == 0) {
      exit_code = RunCertify(*certify, std::cout);
      return;
    }
    if (!hooks.until_decided) throw InputError("certify --until-decided: this build has no campaign runner");
    if (until->out_dir.empty()) throw InputError("certify --until-decided: --out DIR is required");
    if (!certify->spec_file.empty() || !certify->estimates.empty())
      throw InputError("certify --until-decided: --spec and --estimate apply to a results database, not a campaign");
    until->campaign_file = certify->db_path;
    until->json = certify->json;
    exit_code = hooks.until_decided(*until);
  });

  auto compare = std::make_shared<CompareOptions>();
  auto* cmp = app.add_subcommand(
      "compare", "compare a run against a baseline (database or baseline JSON); exit 1 on a regression");
  cli::AddInput(cmp, "baseline", &compare->baseline, "baseline: results database or baseline JSON")->required();
  cli::AddInput(cmp, "results", &compare->results_db, "tonight's results database")->required();
  cli::AddReal(cmp, "--alpha", &compare->alpha, 1e-12, 0.999999,
               "family-wise significance level (Holm over requirements and impulse bins)")
      ->capture_default_str();
  cli::AddOutput(cmp, "--out", &compare->out_dir, "folder for compare.md and compare.html (default: the results' folder)");
  cli::AddReal(cmp, "--margin-effect", &compare->margin_effect, 0.0, 1e6,
               "smallest effect the margin gate flags (mean worsening of paired worst margins over the "
               "baseline's interquartile range; docs/nightly.md §5)")
      ->capture_default_str();
  cmp->add_flag("--allow-incomplete", compare->allow_incomplete,
               "compare incomplete databases (killed, interrupted, still being written), saying so");
  cmp->callback([compare, &exit_code] { exit_code = RunCompare(*compare, std::cout); });

  auto diff = std::make_shared<DiffOptions>();
  auto* dif = app.add_subcommand(
      "diff", "pair two runs of the same scenarios (two plants or two builds): agreement, McNemar, triage");
  cli::AddInput(dif, "a", &diff->a_db, "results database A")->required();
  cli::AddInput(dif, "b", &diff->b_db, "results database B (the same scenarios)")->required();
  cli::AddOutput(dif, "--out", &diff->out_dir, "folder for diff.json and diff.html (default: the current folder)");
  cli::AddReal(dif, "--cp-threshold", &diff->thresholds.cp_threshold_m, 0.0, 1000.0,
               "capture points this far apart (m, world frame) count as diverged")
      ->capture_default_str();
  cli::AddReal(dif, "--step-time-tol", &diff->thresholds.step_time_tol_s, 0.0, 1000.0,
               "controller steps further apart than this (s) differ")
      ->capture_default_str();
  cli::AddReal(dif, "--foothold-tol", &diff->thresholds.foothold_tol_m, 0.0, 1000.0,
               "footholds further apart than this (m) differ")
      ->capture_default_str();
  dif->add_option("--triage-limit", diff->triage_limit,
                  "replay at most this many disagreeing episodes (those disagreeing on a fall first)")
      ->check(cli::IntegerIn(0, 1000000))
      ->capture_default_str();
  cli::AddThreads(dif, &diff->threads, "replay threads (default: all cores)");
  dif->add_flag("--allow-incomplete", diff->allow_incomplete, "diff incomplete databases, saying so");
  const auto replay = hooks.replay_trace;
  dif->callback([diff, replay, &exit_code] { exit_code = RunDiff(*diff, replay, std::cout); });

  RegisterHistoryCommands(app, hooks, exit_code);
}

}  // namespace gaitproof
