#include "engine/formula_check.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "engine/trace_recorder.h"
#include "stl/stl.h"

namespace gaitproof {

namespace {

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// The trace's time column and its fixed sampling period. A trace file's line of sample k is
/// k + 2 (the header is line 1).
double SamplingPeriod(const Trace& trace, const std::string& origin, std::string* time_column) {
  time_column->clear();
  for (const char* name : {"time_s", "t"})
    for (const std::string& c : trace.columns)
      if (time_column->empty() && c == name) *time_column = name;
  if (time_column->empty()) throw InputError(origin + ": expected a time column 'time_s' or 't'");
  const std::size_t n = trace.rows.size();
  if (n < 2) throw InputError(origin + ": expected at least 2 samples (the period comes from the time column)");
  const std::vector<double> t = trace.Values(*time_column);
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(t[k]))
      throw InputError(origin + ":" + std::to_string(k + 2) + ": column '" + *time_column +
                       "': expected a finite time, got " + Fmt(t[k]));
  const double period = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  if (!(period > 0.0)) throw InputError(origin + ": column '" + *time_column + "': expected increasing times");
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(t[k] - t[k - 1] - period) > 1e-6 * period)
      throw InputError(origin + ":" + std::to_string(k + 2) + ": column '" + *time_column + "': expected samples every " +
                       Fmt(period) + " s, got a step of " + Fmt(t[k] - t[k - 1]) + " s");
  return period;
}

}  // namespace

FormulaCheck CheckFormula(const Trace& trace, const std::string& formula, const std::map<std::string, double>& constants,
                          const std::string& trace_origin, const std::string& formula_origin) {
  FormulaCheck out;
  out.samples = trace.rows.size();
  std::vector<stl::Signal> signals;
  for (const std::string& c : trace.columns) {
    std::string unit = "?";
    for (const stl::Signal& s : FormulaSignals())
      if (s.name == c) unit = s.unit;
    signals.push_back({c, unit});
  }
  out.period_s = SamplingPeriod(trace, trace_origin, &out.time_column);
  stl::Formula f;
  try {
    f = stl::Parse(formula, signals, constants);
    stl::Discretise(f, out.period_s);
  } catch (const InputError& e) {
    throw InputError(formula_origin + ": " + e.what());
  }
  std::vector<std::vector<double>> columns(trace.columns.size());
  std::vector<const double*> ptrs(trace.columns.size(), nullptr);
  for (int s : f.signals_used) {
    columns[static_cast<std::size_t>(s)] = trace.Values(trace.columns[static_cast<std::size_t>(s)]);
    ptrs[static_cast<std::size_t>(s)] = columns[static_cast<std::size_t>(s)].data();
  }
  const auto rho = stl::EvaluateOffline(f, ptrs, out.samples);
  const std::vector<double> t = trace.Values(out.time_column);
  const int body = f.VerdictBody();
  out.over_always_body = body >= 0;
  const std::vector<double>& series = rho[static_cast<std::size_t>(body >= 0 ? body : f.root)];
  MarginTracker tracker;
  if (body >= 0) {
    for (std::size_t k = 0; k < out.samples; ++k) tracker.Observe(t[k], series[k], out.period_s);
  } else {
    tracker.Observe(t[0], series[0], out.period_s);
  }
  tracker.FillVerdict(&out.verdict);
  out.unit = stl::UnitOf(f, signals);
  out.series.assign(series.begin(), series.begin() + static_cast<std::ptrdiff_t>(out.samples));
  return out;
}

}  // namespace gaitproof
