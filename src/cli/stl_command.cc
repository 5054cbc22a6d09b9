#include "cli/stl_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/options.h"
#include "core/error.h"
#include "core/monitor.h"
#include "core/requirements.h"
#include "stl/stl.h"
#include "engine/episode.h"
#include "store/trace.h"

namespace gaitproof {
namespace {

struct StlCheckArgs {
  std::string trace_file, formula, requirements_file, id;
};

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

int CmdStlCheck(const StlCheckArgs& a) {
  if (a.formula.empty() && a.id.empty()) throw InputError("stl check: expected --formula F or --requirements FILE --id ID");
  if (!a.id.empty() && a.requirements_file.empty()) throw InputError("stl check: --id " + a.id + " needs --requirements FILE");
  if (!a.id.empty() && !a.formula.empty()) throw InputError("stl check: give --formula or --id, not both");
  RequirementSet set;
  std::string text = a.formula, origin = "--formula";
  if (!a.requirements_file.empty()) {
    set = LoadRequirementSet(a.requirements_file);
    if (!a.id.empty()) {
      bool found = false;
      std::string ids;
      for (std::size_t i = 0; i < set.requirements.size(); ++i) {
        const Requirement& r = set.requirements[i];
        ids += (ids.empty() ? "" : ", ") + r.id;
        if (r.id != a.id) continue;
        found = true;
        if (r.stl.empty())
          throw InputError(a.requirements_file + ": requirement '" + a.id + "' is a monitor requirement ('" + r.monitor +
                           "'), expected one with 'stl'");
        text = r.stl;
        origin = a.requirements_file + ": key 'requirements[" + std::to_string(i) + "].stl': requirement '" + a.id + "'";
      }
      if (!found) throw InputError(a.requirements_file + ": no requirement '" + a.id + "'; expected one of: " + ids);
    }
  }

  const Trace trace = Trace::ReadCsv(a.trace_file);
  const std::size_t n = trace.rows.size();
  // The signals are the trace's columns; a known signal keeps its unit.
  std::vector<stl::Signal> signals;
  for (const std::string& c : trace.columns) {
    std::string unit = "?";
    for (const stl::Signal& s : FormulaSignals())
      if (s.name == c) unit = s.unit;
    signals.push_back({c, unit});
  }
  std::string time_column;
  for (const char* name : {"time_s", "t"})
    for (const std::string& c : trace.columns)
      if (time_column.empty() && c == name) time_column = name;
  if (time_column.empty()) throw InputError(a.trace_file + ": expected a time column 'time_s' or 't'");
  if (n < 2) throw InputError(a.trace_file + ": expected at least 2 samples (the period comes from the time column)");
  const std::vector<double> t = trace.Values(time_column);
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(t[k]))
      throw InputError(a.trace_file + ":" + std::to_string(k + 2) + ": column '" + time_column +
                       "': expected a finite time, got " + Fmt(t[k]));
  const double period = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  if (!(period > 0.0)) throw InputError(a.trace_file + ": column '" + time_column + "': expected increasing times");
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(t[k] - t[k - 1] - period) > 1e-6 * period)
      throw InputError(a.trace_file + ":" + std::to_string(k + 2) + ": column '" + time_column +
                       "': expected samples every " + Fmt(period) + " s, got a step of " + Fmt(t[k] - t[k - 1]) + " s");

  stl::Formula f;
  try {
    f = stl::Parse(text, signals, set.constants.values);
    stl::Discretise(f, period);
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
  std::vector<std::vector<double>> columns(trace.columns.size());
  std::vector<const double*> ptrs(trace.columns.size(), nullptr);
  for (int s : f.signals_used) {
    columns[static_cast<std::size_t>(s)] = trace.Values(trace.columns[static_cast<std::size_t>(s)]);
    ptrs[static_cast<std::size_t>(s)] = columns[static_cast<std::size_t>(s)].data();
  }
  const auto rho = stl::EvaluateOffline(f, ptrs, n);
  // The verdict as a monitor keeps it: over the body of an outermost always, else ρ at t0.
  MarginTracker tracker;
  const int body = f.VerdictBody();
  if (body >= 0) {
    for (std::size_t k = 0; k < n; ++k) tracker.Observe(t[k], rho[static_cast<std::size_t>(body)][k], period);
  } else {
    tracker.Observe(t[0], rho[static_cast<std::size_t>(f.root)][0], period);
  }
  Verdict v;
  tracker.FillVerdict(&v);
  const std::string unit = stl::UnitOf(f, signals);
  std::printf("formula: %s\n", text.c_str());
  std::printf("trace: %s (%zu samples every %s s, time column %s)\n", a.trace_file.c_str(), n, Fmt(period).c_str(),
              time_column.c_str());
  std::printf("robustness at the first sample: %s %s%s\n", Fmt(v.worst_margin).c_str(), unit.c_str(),
              body >= 0 ? " (the worst margin over the defined samples)" : "");
  std::printf("time of the worst point: %s s\n", v.n_samples ? Fmt(v.t_worst_s).c_str() : "none");
  std::printf("first violation: %s\n", v.first_violation_s ? (Fmt(*v.first_violation_s) + " s").c_str() : "none");
  if (body >= 0)
    std::printf("time in violation: %s s; undefined samples: %s s\n", Fmt(v.violation_duration_s).c_str(),
                Fmt(v.undefined_duration_s).c_str());
  std::printf("verdict: %s\n", v.passed ? "passes" : "fails");
  return v.passed ? 0 : 1;
}

}  // namespace

void RegisterStlCommands(CLI::App& app, int& exit_code) {
  auto* stl = app.add_subcommand("stl", "formula requirements (docs/requirements.md)");
  stl->require_subcommand(1);
  auto args = std::make_shared<StlCheckArgs>();
  auto* check = stl->add_subcommand("check", "robustness of a formula over a trace CSV whose columns are its signals");
  check->footer("Exit codes: 0 satisfied (robustness >= 0), 1 violated, 2 bad input.");
  cli::AddInput(check, "trace", &args->trace_file, "trace CSV (gaitproof replay --trace)")->required();
  cli::AddText(check, "--formula", &args->formula, "the formula");
  cli::AddInput(check, "--requirements", &args->requirements_file,
                "requirement set: its named constants, and with --id its formula");
  cli::AddText(check, "--id", &args->id, "the formula requirement to check");
  check->callback([args, &exit_code] { exit_code = CmdStlCheck(*args); });
}

}  // namespace gaitproof
