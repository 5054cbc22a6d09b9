#include "report/envelope_report.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "report/io.h"
#include "report/svg.h"

namespace gaitproof {

namespace {

double Num(const nlohmann::json& v, double def = std::nan("")) { return v.is_number() ? v.get<double>() : def; }

std::string PolarFigure(const nlohmann::json& env, double phase, double max_J) {
  std::vector<double> th, jmax, jfail, pred, nm_x, nm_y;
  for (const auto& c : env["cells"]) {
    if (std::abs(Num(c["phase"]) - phase) > 1e-12) continue;
    th.push_back(Num(c["direction_deg"]) * M_PI / 180.0);
    jmax.push_back(Num(c["impulse_max_Ns"]));
    jfail.push_back(Num(c["impulse_fail_Ns"], max_J));
    pred.push_back(Num(c["predicted_Ns"]));
    if (!c["monotone"].get<bool>()) {
      nm_x.push_back(jmax.back() * std::cos(th.back()));
      nm_y.push_back(jmax.back() * std::sin(th.back()));
    }
  }
  double rmax = 0.0;
  for (std::size_t i = 0; i < th.size(); ++i) {
    rmax = std::max(rmax, std::min(jfail[i], max_J));
    if (std::isfinite(pred[i])) rmax = std::max(rmax, pred[i]);
  }
  if (!(rmax > 0)) rmax = max_J;
  rmax *= 1.1;
  SvgPlot p("phase " + FormatG(phase, 3) + " of the step", {-rmax, rmax, "impulse along +x, walking direction (N·s)"},
            {-rmax, rmax, "impulse along +y, left (N·s)"}, 460, 460);
  p.EqualAspect();
  // Rings at round impulses.
  for (double r : NiceTicks(0.0, rmax, 4)) {
    if (!(r > 0)) continue;
    std::vector<double> x, y;
    for (int k = 0; k <= 72; ++k) {
      x.push_back(r * std::cos(2 * M_PI * k / 72));
      y.push_back(r * std::sin(2 * M_PI * k / 72));
    }
    p.Line(x, y, "#ddd", "", 0.8);
  }
  auto closed = [&](const std::vector<double>& r, std::vector<double>* x, std::vector<double>* y) {
    for (std::size_t i = 0; i <= th.size(); ++i) {
      const std::size_t k = i % th.size();
      if (!std::isfinite(r[k])) continue;
      x->push_back(r[k] * std::cos(th[k]));
      y->push_back(r[k] * std::sin(th[k]));
    }
  };
  std::vector<double> x, y;
  if (!th.empty()) {
    closed(jfail, &x, &y);
    p.Line(x, y, "#c0392b", "fell", 1.4, "5 3");
    x.clear();
    y.clear();
    closed(jmax, &x, &y);
    p.Line(x, y, "#1f5fa8", "survived", 2.0);
    x.clear();
    y.clear();
    closed(pred, &x, &y);
    if (x.size() > 1) p.Line(x, y, "#2e8b57", "capture-region prediction", 1.4, "2 2");
  }
  if (!nm_x.empty()) p.Crosses(nm_x, nm_y, "#e67e22", "non-monotone");
  return p.Render();
}

}  // namespace

std::string EnvelopeHtml(const Manifest& m, const nlohmann::json& env, const std::string& db_path) {
  std::ostringstream h;
  const double max_J = Num(env["max_impulse_Ns"], 1.0);
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof envelope: "
    << XmlEscape(m.campaign_name) << "</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;}"
    << "figure{display:inline-block;margin:0.5em;} table{border-collapse:collapse;font-size:13px;}"
    << "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right;} code{background:#f5f5f5;}</style></head><body>\n";
  h << "<h1>Push-recovery envelope: " << XmlEscape(m.campaign_name) << "</h1>\n";
  h << "<p>One horizontal push through the COM per episode, " << FormatG(Num(env["duration_s"]), 3)
    << " s long, in world direction θ (0° = walking direction, 90° = left), starting at phase φ of the step that "
       "begins at the campaign's first push trigger. Per cell, the largest impulse survived (no fall for the rest "
       "of the episode) was found by bracketing and bisection to "
    << FormatG(Num(env["resolution_Ns"]), 3) << " N·s, searched up to " << FormatG(max_J, 4) << " N·s; "
    << env["episodes"].get<std::int64_t>() << " episodes in <code>" << XmlEscape(db_path)
    << "</code>, each replayable (<code>gaitproof replay " << XmlEscape(db_path) << " --episode ROW</code>). "
       "A cell is non-monotone when a harder push was survived after a softer one fell; its reported impulse is "
       "the largest survived below the smallest that fell.</p>\n";
  std::vector<double> phases;
  for (const auto& c : env["cells"]) {
    const double ph = Num(c["phase"]);
    bool seen = false;
    for (double q : phases) seen = seen || std::abs(q - ph) < 1e-12;
    if (!seen) phases.push_back(ph);
  }
  for (double ph : phases)
    h << "<figure>" << PolarFigure(env, ph, max_J) << "<figcaption>Phase " << FormatG(ph, 3)
      << ": the largest impulse survived (blue) and the smallest that fell (red, dashed) against push direction;"
         " green, dotted: the LIPM capture-region prediction, where the plant is the LIPM.</figcaption></figure>\n";
  h << "<h2>Cells</h2>\n<table><tr><th>direction (°)</th><th>phase</th><th>survived (N·s)</th><th>fell (N·s)</th>"
       "<th>prediction (N·s)</th><th>episodes</th><th>monotone</th><th>rows</th></tr>\n";
  for (const auto& c : env["cells"]) {
    std::string rows;
    for (const auto& e : c["evaluations"]) rows += (rows.empty() ? "" : " ") + std::to_string(e[2].get<std::int64_t>());
    h << "<tr><td>" << FormatG(Num(c["direction_deg"]), 4) << "</td><td>" << FormatG(Num(c["phase"]), 3) << "</td><td>"
      << FormatG(Num(c["impulse_max_Ns"]), 4) << "</td><td>"
      << (c["impulse_fail_Ns"].is_null() ? std::string("none") : FormatG(Num(c["impulse_fail_Ns"]), 4)) << "</td><td>"
      << (c["predicted_Ns"].is_null() ? std::string("") : FormatG(Num(c["predicted_Ns"]), 4)) << "</td><td>"
      << c["episodes"].get<std::int64_t>() << "</td><td>" << (c["monotone"].get<bool>() ? "yes" : "<b>no</b>")
      << "</td><td>" << rows << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  return h.str();
}

std::string WriteEnvelopeReport(const ResultStore& store, const std::string& dir) {
  const auto env = store.GetInfo("envelope");
  if (!env) return {};
  const std::string path = (std::filesystem::path(dir) / "envelope.html").string();
  WriteFileAtomically(path, EnvelopeHtml(store.ReadManifest(), *env, store.path()));
  return path;
}

}  // namespace gaitproof
