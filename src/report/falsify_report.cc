#include "report/falsify_report.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "report/io.h"
#include "report/replay_page.h"
#include "report/svg.h"

namespace gaitproof {

std::string WriteFalsifyReport(const ResultStore& store, const std::string& dir) {
  const auto info = store.GetInfo("falsify");
  if (!info) return {};
  const nlohmann::json& j = *info;
  const Manifest m = store.ReadManifest();
  std::vector<double> x, y;
  for (const auto& v : j["best_so_far"]) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) continue;
    x.push_back(static_cast<double>(x.size() + 1));
    y.push_back(v.get<double>());
  }
  double lo = 0.0, hi = 1.0;
  ExpandToFit(y, &lo, &hi);
  SvgPlot p("best robustness of " + j["requirement"].get<std::string>() + " so far", {0.0, std::max(1.0, static_cast<double>(x.size())), "episodes"},
            {std::min(lo, -0.05), hi, "robustness (worst margin / characteristic scale)"});
  p.HLine(0.0, "#c0392b");
  p.Line(x, y, "#1f5fa8", j["optimizer"].get<std::string>());
  // Replay pages for the episodes this page names (docs/replay.md §3).
  ReplayLinks replay_links(store.path());
  ReplayLinks* links = ReplayPagesAvailable() ? &replay_links : nullptr;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof falsify: "
    << XmlEscape(m.campaign_name) << "</title>\n<style>body{font-family:sans-serif;max-width:900px;margin:2em auto;}"
    << "code{background:#f5f5f5;}</style></head><body>\n<h1>Falsification of " << XmlEscape(j["requirement"].get<std::string>())
    << ": " << XmlEscape(m.campaign_name) << "</h1>\n<p>Optimizer <b>" << XmlEscape(j["optimizer"].get<std::string>())
    << "</b>, seed " << j["seed"].dump() << ", " << j["dimensions"].dump() << " dimensions, budget " << j["budget"].dump()
    << " episodes, " << j["episodes"].dump() << " run. ";
  if (j["falsified"].get<bool>()) {
    h << "Falsified at episode <b>" << j["episodes_to_first_falsification"].dump() << "</b>; best robustness "
      << FormatG(j["best_robustness"].get<double>(), 4) << " (row " << j["best_row"].dump() << "). Replay: <code>"
      << XmlEscape(j["replay"].get<std::string>()) << "</code>";
    if (links) h << "; " << links->Link(j["best_row"].get<std::int64_t>(), "its replay page");
    if (j["minimise_impulse"].get<bool>())
      h << "; the smallest total impulse among falsifiers: " << FormatG(j["best_impulse_Ns"].get<double>(), 4)
        << " N·s (row " << j["smallest_impulse_row"].dump() << ")";
    h << ". <code>gaitproof report</code> on the database draws the worst episode's trace.</p>\n";
  } else {
    h << "Not falsified within the budget; best robustness " << FormatG(j["best_robustness"].get<double>(), 4)
      << ". An unfalsified search is no proof: it is " << j["episodes"].dump() << " episodes of one optimizer.</p>\n";
  }
  h << "<figure>" << p.Render() << "<figcaption>Best robustness after each episode; below the red line the requirement "
    << "is violated.</figcaption></figure>\n";
  if (j["best_row"].get<std::int64_t>() >= 0) {
    const EpisodeResult r = store.Read(j["best_row"].get<std::int64_t>());
    h << "<h2>The pushes of the best scenario</h2>\n<table><tr><th>t (s)</th><th>force (N)</th><th>impulse (N·s)</th>"
         "<th>support</th><th>phase</th></tr>\n";
    for (const PushRecord& push : r.params.pushes)
      h << "<tr><td>" << FormatG(push.t_s, 5) << "</td><td>" << XmlEscape(PushToJson(push)["force_N"].dump())
        << "</td><td>" << FormatG(push.impulse_Ns, 4) << "</td><td>" << XmlEscape(push.support) << "</td><td>"
        << FormatG(push.phase, 3) << "</td></tr>\n";
    h << "</table>\n";
  }
  if (links) h << links->NoteHtml(dir);
  h << "</body></html>\n";
  const std::string path = (std::filesystem::path(dir) / "falsify.html").string();
  WriteFileAtomically(path, h.str());
  return path;
}

}  // namespace gaitproof
