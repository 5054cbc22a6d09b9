#pragma once
/// A formula judged over a recorded trace, offline: the one implementation behind
/// `gaitproof stl check` and the public API's StlCheck. The trace's columns are the signals (a
/// column named as a formula signal keeps its unit, others are unitless "?"); its time column is
/// `time_s` or `t`, sampled at a fixed period; the verdict is kept as a monitor keeps it (over the
/// body of an outermost `always`, else the robustness at the first sample).
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/monitor.h"
#include "store/trace.h"

namespace gaitproof {

struct FormulaCheck {
  std::string time_column;
  double period_s{0.0};
  std::size_t samples{0};
  std::string unit;               ///< the robustness's unit
  bool over_always_body{false};   ///< the verdict is over an outermost always's body
  Verdict verdict;
  std::vector<double> series;     ///< the robustness the verdict reads, per sample
};

/// Judges `formula` over `trace`. InputError naming `trace_origin` (with the file's line of a
/// bad sample) for a trace without a time column, fewer than 2 samples, a non-finite or uneven
/// time; naming `formula_origin` for a formula that does not parse or names an unknown signal.
/// `constants` are the named constants a requirement file defines.
FormulaCheck CheckFormula(const Trace& trace, const std::string& formula, const std::map<std::string, double>& constants,
                          const std::string& trace_origin, const std::string& formula_origin);

}  // namespace gaitproof
