#include "report/estimate_report.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "report/io.h"
#include "report/replay_page.h"
#include "report/svg.h"

namespace gaitproof {

const char* const kEstimateIsNotACertificate =
    "The certificate of record is the Clopper-Pearson bound from plain Monte Carlo episodes drawn from the "
    "campaign's distribution: it holds with the stated confidence whatever the failure domain looks like. A "
    "rare-event estimate spends fewer episodes by steering them toward failure, so its interval rests on the "
    "method's own variance estimate and assumptions (an approximate interval, checked against plain Monte "
    "Carlo where that is affordable) and is evidence beside the certificate, never a substitute for it.";

namespace {

std::string Num(const nlohmann::json& v, int digits = 4) {
  return v.is_number() ? FormatG(v.get<double>(), digits) : std::string("—");
}

}  // namespace

std::string WriteEstimateReport(const ResultStore& store, const std::string& dir) {
  const auto info = store.GetInfo("estimate");
  if (!info) return {};
  const nlohmann::json& j = *info;
  const nlohmann::json& e = j["estimate"];
  const Manifest m = store.ReadManifest();
  // Replay pages for the episodes this page names (docs/replay.md §3).
  ReplayLinks replay_links(store.path());
  ReplayLinks* links = ReplayPagesAvailable() ? &replay_links : nullptr;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof estimate: "
    << XmlEscape(m.campaign_name) << "</title>\n<style>" << PageCss() << "</style></head><body>\n<h1>Estimate of P("
    << XmlEscape(j["requirement"].get<std::string>()) << " fails): " << XmlEscape(m.campaign_name) << "</h1>\n";
  h << "<table><tr><th>method</th><td>" << XmlEscape(e["method"].get<std::string>()) << " (seed " << j["seed"].dump()
    << ", " << j["per_level"].dump() << " per level, p0 " << Num(j["p0"]) << ")</td></tr>\n";
  if (e["converged"].get<bool>()) {
    h << "<tr><th>estimate</th><td><b>" << Num(e["probability"]) << "</b></td></tr>\n"
      << "<tr><th>coefficient of variation</th><td>" << Num(e["coefficient_of_variation"], 3) << "</td></tr>\n"
      << "<tr><th>" << Num(e["interval"]["confidence"], 3) << " interval</th><td>[" << Num(e["interval"]["lo"]) << ", "
      << Num(e["interval"]["hi"]) << "]: " << XmlEscape(e["interval"]["definition"].get<std::string>()) << "</td></tr>\n"
      << "<tr><th>effective sample size</th><td>" << Num(e["effective_sample_size"], 4) << "</td></tr>\n";
  } else {
    h << "<tr><th>estimate</th><td>none: " << XmlEscape(e.value("note", std::string())) << "</td></tr>\n";
  }
  h << "<tr><th>episodes run</th><td>" << e["episodes"].dump() << " (" << e["failures"].dump()
    << " in the failure domain)</td></tr>\n<tr><th>plain Monte Carlo for the same CoV</th><td>"
    << Num(e["plain_mc_episodes_for_same_cov"], 3) << " episodes"
    << (e.contains("plain_mc_episodes_for_same_cov_correlated_levels") &&
                e["plain_mc_episodes_for_same_cov_correlated_levels"].is_number()
            ? " (" + Num(e["plain_mc_episodes_for_same_cov_correlated_levels"], 3) +
                  " for the interval's CoV, levels fully correlated)"
            : std::string())
    << "</td></tr>\n<tr><th>dimensions</th><td>"
    << j["dimensions"].size() << " (" << XmlEscape(j["noise"].get<std::string>()) << ")</td></tr>\n</table>\n";
  h << "<p><b>An estimate, not a certificate.</b> " << XmlEscape(kEstimateIsNotACertificate) << "</p>\n";
  if (e.contains("level_thresholds") && !e["level_thresholds"].empty()) {
    std::vector<double> x, y;
    for (const auto& t : e["level_thresholds"]) {
      x.push_back(static_cast<double>(x.size() + 1));
      y.push_back(t.get<double>());
    }
    double lo = 0.0, hi = 1.0;
    ExpandToFit(y, &lo, &hi);
    SvgPlot p("subset simulation: the threshold of each level", {0.5, static_cast<double>(x.size()) + 0.5, "level"},
              {std::min(lo, -0.05), hi, "limit-state threshold (robustness)"});
    p.HLine(0.0, "#c0392b");
    p.Line(x, y, "#1f5fa8", "threshold");
    h << "<figure>" << p.Render() << "<figcaption>Each level keeps the fraction p0 of its samples with the lowest "
      << "robustness; the last level's threshold is the failure threshold 0 (red).</figcaption></figure>\n";
  }
  h << "<h2>Failure samples</h2>\n";
  if (j["failure_samples"].empty()) {
    h << "<p>No episode fell in the failure domain.</p>\n";
  } else {
    h << "<p>" << j["failure_rows"].size() << " episodes in the failure domain; the first "
      << j["failure_samples"].size() << " with their pushes:</p>\n<table><tr><th>row</th><th>pushes (t s: force N)</th>"
      << "<th>replay</th></tr>\n";
    for (const auto& f : j["failure_samples"]) {
      const std::int64_t row = f["row"].get<std::int64_t>();
      const EpisodeResult r = store.Read(row);
      std::ostringstream pushes;
      for (const PushRecord& push : r.params.pushes)
        pushes << FormatG(push.t_s, 4) << ": " << PushToJson(push)["force_N"].dump() << "; ";
      h << "<tr><td>" << row << "</td><td>" << XmlEscape(pushes.str()) << "</td><td><code>"
        << XmlEscape(f["replay"].get<std::string>()) << "</code>"
        << (links ? " " + links->Link(row, "replay page") : std::string()) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  if (links) h << links->NoteHtml(dir);
  h << "</body></html>\n";
  const std::string path = (std::filesystem::path(dir) / "estimate.html").string();
  WriteFileAtomically(path, h.str());
  return path;
}

}  // namespace gaitproof
