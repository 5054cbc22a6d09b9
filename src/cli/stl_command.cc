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
#include "engine/formula_check.h"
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

  const FormulaCheck check =
      CheckFormula(Trace::ReadCsv(a.trace_file), text, set.constants.values, a.trace_file, origin);
  const Verdict& v = check.verdict;
  const bool body = check.over_always_body;
  const std::size_t n = check.samples;
  const double period = check.period_s;
  const std::string& time_column = check.time_column;
  const std::string& unit = check.unit;
  std::printf("formula: %s\n", text.c_str());
  std::printf("trace: %s (%zu samples every %s s, time column %s)\n", a.trace_file.c_str(), n, Fmt(period).c_str(),
              time_column.c_str());
  std::printf("robustness at the first sample: %s %s%s\n", Fmt(v.worst_margin).c_str(), unit.c_str(),
              body ? " (the worst margin over the defined samples)" : "");
  std::printf("time of the worst point: %s s\n", v.n_samples ? Fmt(v.t_worst_s).c_str() : "none");
  std::printf("first violation: %s\n", v.first_violation_s ? (Fmt(*v.first_violation_s) + " s").c_str() : "none");
  if (body)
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
