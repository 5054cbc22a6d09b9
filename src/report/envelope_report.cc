#include "report/envelope_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "report/io.h"
#include "report/svg.h"

namespace gaitproof {

namespace {

double Num(const nlohmann::json& v, double def = std::nan("")) { return v.is_number() ? v.get<double>() : def; }

/// The polar plane of one phase's envelope (impulse along x and y, equal aspect, out to ±rmax)
/// with grey rings at round impulses.
SvgPlot PolarImpulsePlot(double phase, double rmax) {
  SvgPlot p("phase " + FormatG(phase, 3) + " of the step", {-rmax, rmax, "impulse along +x, walking direction (N·s)"},
            {-rmax, rmax, "impulse along +y, left (N·s)"}, 460, 460);
  p.EqualAspect();
  for (double r : NiceTicks(0.0, rmax, 4)) {
    if (!(r > 0)) continue;
    std::vector<double> x, y;
    for (int k = 0; k <= 72; ++k) {
      x.push_back(r * std::cos(2 * M_PI * k / 72));
      y.push_back(r * std::sin(2 * M_PI * k / 72));
    }
    p.Line(x, y, "#ddd", "", 0.8);
  }
  return p;
}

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
  SvgPlot p = PolarImpulsePlot(phase, rmax);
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

/// The row of a cell's evaluation at `impulse` with outcome `survived` (-1 when none).
std::int64_t DecidingRow(const nlohmann::json& cell, const nlohmann::json& impulse, bool survived) {
  if (impulse.is_null()) return -1;
  for (const auto& e : cell["evaluations"])
    if (e[1].get<bool>() == survived && std::abs(e[0].get<double>() - impulse.get<double>()) <= 1e-12 * (1.0 + std::abs(impulse.get<double>())))
      return e[2].get<std::int64_t>();
  return -1;
}

std::string DecidingLinks(const nlohmann::json& cell, ReplayLinks* links) {
  std::string out;
  const std::int64_t survived = DecidingRow(cell, cell["impulse_max_Ns"], true);
  const std::int64_t fell = DecidingRow(cell, cell["impulse_fail_Ns"], false);
  if (survived >= 0) out += links->Link(survived, "survived");
  if (fell >= 0) out += std::string(out.empty() ? "" : " ") + links->Link(fell, "fell");
  return out;
}

}  // namespace

std::string EnvelopeHtml(const Manifest& m, const nlohmann::json& env, const std::string& db_path, ReplayLinks* links,
                         const std::string& page_dir) {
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
       "<th>prediction (N·s)</th><th>episodes</th><th>monotone</th><th>rows</th>"
    << (links ? "<th>replay</th>" : "") << "</tr>\n";
  for (const auto& c : env["cells"]) {
    std::string rows;
    for (const auto& e : c["evaluations"]) rows += (rows.empty() ? "" : " ") + std::to_string(e[2].get<std::int64_t>());
    h << "<tr><td>" << FormatG(Num(c["direction_deg"]), 4) << "</td><td>" << FormatG(Num(c["phase"]), 3) << "</td><td>"
      << FormatG(Num(c["impulse_max_Ns"]), 4) << "</td><td>"
      << (c["impulse_fail_Ns"].is_null() ? std::string("none") : FormatG(Num(c["impulse_fail_Ns"]), 4)) << "</td><td>"
      << (c["predicted_Ns"].is_null() ? std::string("") : FormatG(Num(c["predicted_Ns"]), 4)) << "</td><td>"
      << c["episodes"].get<std::int64_t>() << "</td><td>" << (c["monotone"].get<bool>() ? "yes" : "<b>no</b>")
      << "</td><td>" << rows << "</td>" << (links ? "<td>" + DecidingLinks(c, links) + "</td>" : "") << "</tr>\n";
  }
  h << "</table>\n";
  if (links) h << links->NoteHtml(page_dir);
  h << "</body></html>\n";
  return h.str();
}

std::string WriteEnvelopeReport(const ResultStore& store, const std::string& dir, std::string* replay_command) {
  const auto env = store.GetInfo("envelope");
  if (!env) return {};
  const std::string path = (std::filesystem::path(dir) / "envelope.html").string();
  ReplayLinks links(store.path());
  WriteFileAtomically(path, EnvelopeHtml(store.ReadManifest(), *env, store.path(), ReplayPagesAvailable() ? &links : nullptr, dir));
  if (replay_command) *replay_command = links.empty() ? std::string() : links.Command(dir);
  return path;
}

namespace {

struct Boundary {
  std::map<long, double> survived;  // key: direction in millidegrees
  std::map<long, double> fell;
};

long Key(double v) { return std::lround(v * 1000.0); }

/// Per phase (key: millionths), the boundary of each direction of an envelope.json record.
std::map<long, Boundary> Boundaries(const nlohmann::json& env, const std::string& source) {
  if (!env.is_object() || !env.contains("cells") || !env["cells"].is_array() || !env.contains("max_impulse_Ns"))
    throw InputError(source + ": not an envelope record (expected the envelope.json that gaitproof envelope writes)");
  std::map<long, Boundary> out;
  const double max_J = Num(env["max_impulse_Ns"], 1.0);
  for (const auto& c : env["cells"]) {
    if (!c.is_object() || !c.contains("phase") || !c.contains("direction_deg") || !c.contains("impulse_max_Ns"))
      throw InputError(source + ": a cell without phase, direction_deg or impulse_max_Ns");
    Boundary& b = out[std::lround(Num(c["phase"]) * 1e6)];
    b.survived[Key(Num(c["direction_deg"]))] = Num(c["impulse_max_Ns"]);
    b.fell[Key(Num(c["direction_deg"]))] = Num(c.value("impulse_fail_Ns", nlohmann::json()), max_J);
  }
  return out;
}

std::string CompareFigure(double phase, const Boundary& a, const std::string& la, const Boundary& b,
                          const std::string& lb) {
  double rmax = 0.0;
  for (const auto* m : {&a.survived, &b.survived})
    for (const auto& [k, v] : *m) rmax = std::max(rmax, v);
  if (!(rmax > 0)) rmax = 1.0;
  rmax *= 1.15;
  SvgPlot p = PolarImpulsePlot(phase, rmax);
  auto draw = [&](const std::map<long, double>& m, const std::string& color, const std::string& legend, const char* dash) {
    std::vector<double> x, y;
    for (const auto& [k, v] : m) {
      x.push_back(v * std::cos(static_cast<double>(k) / 1000.0 * M_PI / 180.0));
      y.push_back(v * std::sin(static_cast<double>(k) / 1000.0 * M_PI / 180.0));
    }
    if (!x.empty()) {
      x.push_back(x.front());
      y.push_back(y.front());
    }
    p.Line(x, y, color, legend, 2.0, dash);
  };
  draw(a.survived, "#1f5fa8", la + ": survived", "");
  draw(b.survived, "#c0392b", lb + ": survived", "6 3");
  return p.Render();
}

}  // namespace

EnvelopeComparison CompareEnvelopes(const nlohmann::json& a, const std::string& la, const std::string& sa,
                                    const nlohmann::json& b, const std::string& lb, const std::string& sb) {
  const std::map<long, Boundary> ba = Boundaries(a, sa), bb = Boundaries(b, sb);
  EnvelopeComparison out;
  std::ostringstream csv, figs, rows;
  csv << "direction_deg,phase," << la << "_impulse_max_Ns," << lb << "_impulse_max_Ns,ratio\n";
  std::vector<double> all_ratios;
  std::ostringstream summary;
  for (const auto& [ph, A] : ba) {
    const auto it = bb.find(ph);
    if (it == bb.end()) continue;
    const Boundary& B = it->second;
    const double phase = static_cast<double>(ph) / 1e6;
    std::vector<double> ratios;
    double weak_a = 1e300, weak_b = 1e300, dir_a = 0, dir_b = 0;
    for (const auto& [k, va] : A.survived) {
      const auto jt = B.survived.find(k);
      if (jt == B.survived.end()) continue;
      const double vb = jt->second;
      const double ratio = va > 0 ? vb / va : std::nan("");
      ++out.common_cells;
      if (std::isfinite(ratio)) {
        ratios.push_back(ratio);
        all_ratios.push_back(ratio);
      }
      if (va < weak_a) { weak_a = va; dir_a = static_cast<double>(k) / 1000.0; }
      if (vb < weak_b) { weak_b = vb; dir_b = static_cast<double>(k) / 1000.0; }
      csv << FormatG(static_cast<double>(k) / 1000.0, 6) << ',' << FormatG(phase, 6) << ',' << FormatG(va, 6) << ',' << FormatG(vb, 6) << ','
          << (std::isfinite(ratio) ? FormatG(ratio, 4) : std::string("nan")) << '\n';
      rows << "<tr><td>" << FormatG(static_cast<double>(k) / 1000.0, 4) << "</td><td>" << FormatG(phase, 3) << "</td><td>" << FormatG(va, 4)
           << "</td><td>" << FormatG(vb, 4) << "</td><td>" << (std::isfinite(ratio) ? FormatG(ratio, 3) : "") << "</td></tr>\n";
    }
    if (ratios.empty()) continue;
    std::sort(ratios.begin(), ratios.end());
    const double med = ratios[ratios.size() / 2];
    figs << "<figure>" << CompareFigure(phase, A, la, B, lb) << "<figcaption>Phase " << FormatG(phase, 3)
         << ": the largest impulse survived against push direction, " << XmlEscape(la) << " (blue) and " << XmlEscape(lb)
         << " (red, dashed).</figcaption></figure>\n";
    summary << "<tr><td>" << FormatG(phase, 3) << "</td><td>" << ratios.size() << "</td><td>" << FormatG(weak_a, 4) << " at "
            << FormatG(dir_a, 4) << "°</td><td>" << FormatG(weak_b, 4) << " at " << FormatG(dir_b, 4) << "°</td><td>"
            << FormatG(ratios.front(), 3) << "</td><td>" << FormatG(med, 3) << "</td><td>" << FormatG(ratios.back(), 3)
            << "</td></tr>\n";
  }
  if (out.common_cells == 0)
    throw InputError(sb + ": shares no cell (phase and direction) with " + sa +
                     " (compare envelopes whose phases and directions overlap, e.g. 24 x 4 against 72 x 8)");
  std::sort(all_ratios.begin(), all_ratios.end());
  out.median_ratio = all_ratios.empty() ? std::nan("") : all_ratios[all_ratios.size() / 2];
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof envelopes: " << XmlEscape(la)
    << " and " << XmlEscape(lb) << "</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;}"
    << "figure{display:inline-block;margin:0.5em;} table{border-collapse:collapse;font-size:13px;}"
    << "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right;}</style></head><body>\n";
  h << "<h1>Push-recovery envelopes: " << XmlEscape(la) << " and " << XmlEscape(lb) << "</h1>\n";
  h << "<p>The largest impulse survived per push direction and step phase, on the cells both envelopes have ("
    << out.common_cells << " cells). Ratio: " << XmlEscape(lb) << " / " << XmlEscape(la) << "; median over all common cells "
    << FormatG(out.median_ratio, 3) << ". Resolutions: " << FormatG(Num(a["resolution_Ns"]), 3) << " and "
    << FormatG(Num(b["resolution_Ns"]), 3) << " N·s.</p>\n";
  h << "<table><tr><th>phase</th><th>cells</th><th>weakest, " << XmlEscape(la) << " (N·s)</th><th>weakest, " << XmlEscape(lb)
    << " (N·s)</th><th>ratio min</th><th>median</th><th>max</th></tr>\n"
    << summary.str() << "</table>\n";
  h << figs.str();
  h << "<h2>Cells</h2>\n<table><tr><th>direction (°)</th><th>phase</th><th>" << XmlEscape(la) << " (N·s)</th><th>"
    << XmlEscape(lb) << " (N·s)</th><th>ratio</th></tr>\n"
    << rows.str() << "</table>\n</body></html>\n";
  out.html = h.str();
  out.csv = csv.str();
  return out;
}

}  // namespace gaitproof
