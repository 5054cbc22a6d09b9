#pragma once
/// `gaitproof report DB [--out DIR] [--baseline FILE]`: from a results database, a single
/// self-contained report.html (inline SVG, no scripts, no network), summary.json, summary.md
/// and junit.xml, and optionally a baseline JSON for `compare`.
///
/// The HTML holds: the campaign and its provenance; the requirement table with the one-sided
/// Clopper-Pearson bounds; survival against push impulse (binned, two-sided Clopper-Pearson
/// band); failure maps by push direction and gait phase (one per stance side); a histogram of
/// each requirement's worst margin; the worst episode's trace in the ground plane (COM,
/// capture point, ZMP, footholds) and against time; the failing episodes with their replay
/// commands. Reports read the store and never simulate: the worst episode's trace comes from a
/// TraceProvider supplied by the caller (the CLI replays the episode).
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "report/analysis.h"
#include "store/trace.h"

namespace gaitproof {

/// Returns the per-tick trace of episode `index` of the database being reported (throws on
/// failure; the report then says the trace is unavailable and why).
using TraceProvider = std::function<Trace(std::int64_t index)>;

/// The worst episode's trace, or why there is none.
struct WorstTrace {
  std::optional<Trace> trace;
  std::string unavailable_reason;
};

class ReplayLinks;  // report/replay_page.h

/// report.html content. `links`, when given, links the worst episode, every fall (the first
/// kMaxLinkedFalls) and the failing episodes listed to their replay pages and collects them.
std::string ReportHtml(const CampaignAnalysis& a, const WorstTrace& worst, ReplayLinks* links = nullptr,
                       const std::string& page_dir = ".");
/// How many falls report.html links to a replay page (the others are listed by index).
constexpr std::size_t kMaxLinkedFalls = 50;

struct ReportOptions {
  std::string db_path;
  std::string out_dir;        ///< empty: the database's folder
  std::string baseline_file;  ///< empty: no baseline (report/baseline.h, BaselineJson)
  /// Report on a database that a run is still writing, or (with a baseline) an incomplete one.
  bool allow_incomplete{false};
};

/// Runs the command: writes the files (each atomically), lists them on `out`.
void RunReport(const ReportOptions& options, const TraceProvider& trace_provider, std::ostream& out);

}  // namespace gaitproof
