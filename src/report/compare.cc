#include "report/compare.h"

#include "report/completeness.h"
#include "report/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "report/io.h"
#include "report/svg.h"
#include "report/world.h"

namespace gaitproof {

namespace {

constexpr const char* kProtocolKeys =
    "the world must agree: plant, plant_options, gait, duration_s, faults, seed, the robot's "
    "physics and hardware and the requirement ids, monitors and monitor parameters "
    "(docs/nightly.md §4)";

bool IsSqliteFile(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file + ": is a directory, expected a baseline (a results database or a baseline JSON)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open the baseline (expected a results database or a baseline JSON)");
  char head[16] = {};
  in.read(head, sizeof head);
  return in.gcount() == 16 && std::memcmp(head, "SQLite format 3", 16) == 0;
}

std::string BinLabel(const BinCount& b) {
  return "[" + FormatG(b.lo_Ns, 3) + ", " + FormatG(b.hi_Ns, 3) + ") N·s";
}

std::string ReplayCommand(const std::string& db, std::int64_t i) {
  return "gaitproof replay " + db + " --episode " + std::to_string(i) + " --trace episode_" +
         std::to_string(i) + ".csv";
}

std::string Rate(std::int64_t k, std::int64_t n) {
  if (n == 0) return "—";
  return FormatG(100.0 * static_cast<double>(k) / static_cast<double>(n), 3) + " %";
}

std::string MarginText(const std::optional<double>& m, const std::string& unit) {
  return m ? FormatG(*m, 4) + " " + unit : "—";
}

std::string DeltaText(const CompareRow& r) {
  if (!r.worst_base || !r.worst_new) return "—";
  const double d = *r.worst_new - *r.worst_base;
  return (d > 0 ? "+" : "") + FormatG(d, 3) + " " + r.unit;
}

/// Paired shift of a per-episode quantity over the shared indices; `higher_is_worse` orients
/// the test. nullopt when either side has no per-episode values.
std::optional<PairedShift> Paired(const RunSide& base, const std::vector<double>& vb, const RunSide& now,
                                  const std::vector<double>& vn, const std::vector<std::int64_t>& shared,
                                  bool higher_is_worse) {
  if (vb.size() != base.indices.size() || vn.size() != now.indices.size() || vb.empty() || vn.empty())
    return std::nullopt;
  std::vector<double> worse;
  std::size_t ib = 0, in = 0;
  for (std::int64_t i : shared) {
    while (base.indices[ib] < i) ++ib;
    while (now.indices[in] < i) ++in;
    const double b = vb[ib], t = vn[in];
    if (!std::isfinite(b) || !std::isfinite(t)) continue;
    worse.push_back(higher_is_worse ? t - b : b - t);
  }
  PairedShift p;
  p.pairs = static_cast<std::int64_t>(worse.size());
  p.test = stats::WilcoxonSignedRank(worse);
  p.median_change = higher_is_worse ? p.test.median : 0.0 - p.test.median;  // never -0
  double sum = 0.0;
  for (double w : worse) sum += w;
  const double mean_worse = worse.empty() ? 0.0 : sum / static_cast<double>(worse.size());
  p.mean_change = higher_is_worse ? mean_worse : 0.0 - mean_worse;
  return p;
}

/// "median change unit, p"; a fraction (unit "%") is shown in percentage points.
std::string ShiftText(const std::optional<PairedShift>& s, const std::string& unit) {
  if (!s) return "—";
  if (s->pairs == 0) return "no pairs";
  const bool pct = unit == "%";
  const double v = pct ? 100.0 * s->median_change : s->median_change;
  return (v > 0 ? "+" : "") + FormatG(v, 3) + " " + (pct ? "pp" : unit) + ", " + FormatProbability(s->test.p_greater);
}

/// The dotted paths of the changed system-under-test keys.
std::vector<std::string> ChangedSystemUnderTestKeys(const RunSide& b, const RunSide& t) {
  std::vector<std::string> keys;
  auto add = [&](const std::string& prefix, const nlohmann::json& x, const nlohmann::json& y) {
    for (const auto& line : DiffJson(x, y, 50)) {
      std::string path = line.substr(0, line.find(": "));
      if (path == "(root)") path = prefix;
      else if (!prefix.empty()) path = prefix + "." + path;
      keys.push_back(path);
    }
  };
  add("controller", b.controller, t.controller);
  add("robot.limits", b.robot_limits, t.robot_limits);
  add("", SystemUnderTestOf(b.protocol), SystemUnderTestOf(t.protocol));
  return keys;
}

/// The interquartile range of the finite values.
double Iqr(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.size() < 2) return 0.0;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double pos = f * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  return q(0.75) - q(0.25);
}

/// The margin gate over the requirements with paired worst margins (Compare's rows).
void MarginGate(Comparison& c) {
  std::vector<std::size_t> gated;
  std::vector<double> p;
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    CompareRow& r = c.rows[i];
    if (r.kind != "requirement" || !r.margin_shift || r.margin_shift->pairs == 0) continue;
    const double worsening = 0.0 - r.margin_shift->mean_change;  // margins: lower is worse (never -0)
    double iqr = 0.0;
    for (const auto& req : c.baseline.requirements)
      if (req.id == r.label) iqr = Iqr(req.episode_worst_margin);
    r.margin_effect = iqr > 0.0 ? worsening / iqr : (worsening > 0.0 ? HUGE_VAL : 0.0);
    gated.push_back(i);
    p.push_back(r.margin_shift->test.p_greater);
  }
  const auto adjusted = stats::HolmAdjust(p);
  for (std::size_t j = 0; j < gated.size(); ++j) {
    CompareRow& r = c.rows[gated[j]];
    r.p_holm_margin = adjusted[j];
    r.margin_regression = adjusted[j] <= c.alpha && r.margin_effect > 0.0 && r.margin_effect >= c.margin_effect;
    c.margin_regression = c.margin_regression || r.margin_regression;
  }
}

}  // namespace

void CheckSameProtocol(const RunSide& baseline, const RunSide& tonight) {
  const nlohmann::json wb = WorldOf(baseline.protocol), wt = WorldOf(tonight.protocol);
  if (wb == wt) return;
  const auto diffs = DiffJson(wb, wt, 20);
  std::ostringstream os;
  os << "cannot compare " << tonight.source << " with " << baseline.source
     << ": the campaigns follow different protocols (" << kProtocolKeys
     << "; the system under test may differ: the controller, robot.limits, robot.gait and the "
        "robot's software). Differences of the world (baseline vs tonight): ";
  for (std::size_t i = 0; i < diffs.size(); ++i) os << (i ? "; " : "") << diffs[i];
  throw InputError(os.str());
}

RunSide LoadBaseline(const std::string& file) {
  if (IsSqliteFile(file)) {
    const CampaignAnalysis a = AnalyzeDatabase(file);
    RefuseSweep(a, "compare");
    return SideFromAnalysis(a);
  }
  return LoadBaselineJson(file);
}

Comparison Compare(const RunSide& baseline, const CampaignAnalysis& tonight_analysis, double alpha,
                   double margin_effect) {
  if (!(alpha > 0.0 && alpha < 1.0))
    throw InputError("--alpha: expected a significance level in (0, 1), got " + FormatG(alpha, 6));
  if (!(margin_effect >= 0.0) || !std::isfinite(margin_effect))
    throw InputError("--margin-effect: expected a non-negative number, got " + FormatG(margin_effect, 6));
  Comparison c;
  c.margin_effect = margin_effect;
  c.baseline = baseline;
  c.tonight = SideFromAnalysis(tonight_analysis);
  c.tonight_db = tonight_analysis.db_path;
  c.alpha = alpha;
  CheckSameProtocol(c.baseline, c.tonight);
  // Identical protocols give identical requirement lists, unless neither manifest carries a
  // requirement set and the verdicts differ.
  std::vector<std::string> ids_b, ids_t;
  for (const auto& r : c.baseline.requirements) ids_b.push_back(r.id);
  for (const auto& r : c.tonight.requirements) ids_t.push_back(r.id);
  if (ids_b != ids_t)
    throw InputError("cannot compare " + c.tonight.source + " with " + c.baseline.source +
                     ": they judge different requirements");
  for (const auto& line : DiffJson(c.baseline.controller, c.tonight.controller, 10))
    c.allowed_differences.push_back("controller " + line);
  for (const auto& line : DiffJson(c.baseline.robot_limits, c.tonight.robot_limits, 10))
    c.allowed_differences.push_back("robot.limits " + line);
  for (const auto& line : SystemUnderTestChanges(c.baseline.protocol, c.tonight.protocol, 20))
    c.allowed_differences.push_back(line);
  c.changed_keys = ChangedSystemUnderTestKeys(c.baseline, c.tonight);

  std::vector<std::int64_t> shared;
  std::set_intersection(c.baseline.indices.begin(), c.baseline.indices.end(),
                        c.tonight.indices.begin(), c.tonight.indices.end(), std::back_inserter(shared));
  c.shared_episodes = static_cast<std::int64_t>(shared.size());

  for (std::size_t j = 0; j < c.tonight.requirements.size(); ++j) {
    const auto& b = c.baseline.requirements[j];
    const auto& t = c.tonight.requirements[j];
    CompareRow row;
    row.kind = "requirement";
    row.label = t.id;
    row.unit = t.unit.empty() ? b.unit : t.unit;
    row.k_base = b.k;
    row.n_base = b.n;
    row.k_new = t.k;
    row.n_new = t.n;
    row.fisher = stats::FisherExact(t.k, t.n, b.k, b.n);
    row.worst_base = b.worst_margin;
    row.worst_new = t.worst_margin;
    if (!shared.empty()) {
      const std::set<std::int64_t> fb(b.failing_episodes.begin(), b.failing_episodes.end());
      const std::set<std::int64_t> ft(t.failing_episodes.begin(), t.failing_episodes.end());
      for (std::int64_t i : shared) {
        const bool now = ft.count(i) > 0, before = fb.count(i) > 0;
        if (now && !before) row.newly_failing.push_back(i);
        if (!now && before) row.newly_passing.push_back(i);
      }
      row.mcnemar = stats::McNemarExact(static_cast<std::int64_t>(row.newly_failing.size()),
                                        static_cast<std::int64_t>(row.newly_passing.size()));
      row.margin_shift = Paired(c.baseline, b.episode_worst_margin, c.tonight, t.episode_worst_margin, shared, false);
      row.violation_shift = Paired(c.baseline, b.episode_violation_fraction, c.tonight, t.episode_violation_fraction, shared, true);
    }
    c.rows.push_back(std::move(row));
  }

  const auto tonight_bins = CountImpulseBins(tonight_analysis, c.baseline.edges_Ns);
  for (std::size_t i = 0; i < tonight_bins.size() && i < c.baseline.bins.size(); ++i) {
    const BinCount& b = c.baseline.bins[i];
    const BinCount& t = tonight_bins[i];
    if (b.n == 0 || t.n == 0) continue;  // no evidence on one side: not part of the family
    CompareRow row;
    row.kind = "impulse bin";
    row.label = BinLabel(b);
    row.unit = "N·s";
    row.k_base = b.k;
    row.n_base = b.n;
    row.k_new = t.k;
    row.n_new = t.n;
    row.fisher = stats::FisherExact(t.k, t.n, b.k, b.n);
    c.rows.push_back(std::move(row));
  }

  std::vector<double> p;
  for (const auto& r : c.rows) p.push_back(r.fisher.p_greater);
  const auto adjusted = stats::HolmAdjust(p);
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    c.rows[i].p_holm = adjusted[i];
    c.rows[i].regression = adjusted[i] <= alpha;
    c.rate_regression = c.rate_regression || c.rows[i].regression;
  }
  MarginGate(c);
  c.regression = c.rate_regression || c.margin_regression;
  return c;
}

std::string CompareMarkdown(const Comparison& c, std::size_t list_limit) {
  std::ostringstream md;
  md << "# gaitproof compare: " << c.tonight.campaign << "\n\n";
  md << "| | baseline | tonight |\n|---|---|---|\n";
  md << "| source | `" << c.baseline.source << "` | `" << c.tonight.source << "` |\n";
  md << "| config hash | `" << c.baseline.config_hash << "` | `" << c.tonight.config_hash << "` |\n";
  md << "| code version | `" << c.baseline.code_version << "` | `" << c.tonight.code_version << "` |\n";
  md << "| controller | `" << c.baseline.controller.dump() << "` | `" << c.tonight.controller.dump() << "` |\n";
  md << "| episodes | " << c.baseline.indices.size() << " | " << c.tonight.indices.size() << " |\n";
  md << "| falls | " << c.baseline.falls << " | " << c.tonight.falls << " |\n\n";
  md << "Same world (`" << WorldHash(c.tonight.protocol).substr(0, 16) << "…`); " << c.shared_episodes
     << " episodes share seed and index (paired).\n";
  if (!c.changed_keys.empty()) {
    md << "System under test changed in " << c.changed_keys.size() << " keys:";
    for (std::size_t i = 0; i < c.changed_keys.size(); ++i) md << (i ? ", `" : " `") << c.changed_keys[i] << "`";
    md << ".\n";
  }
  if (!c.allowed_differences.empty()) {
    md << "Differences that are allowed (what is being compared):\n";
    for (const auto& d : c.allowed_differences) md << "- " << d << "\n";
  }
  md << "\nTest: Fisher's exact test, one-sided p_> (tonight fails more often) as the gate, "
        "two-sided p (R's rule) reported. Multiple comparisons: Holm's step-down adjustment over "
        "all "
     << c.rows.size() << " rows (requirements and impulse bins with episodes on both sides), "
     << "family-wise error α = " << FormatG(c.alpha, 4) << ". McNemar's exact test on the paired "
        "episodes is reported for requirements, and so is Wilcoxon's signed-rank test on the paired "
        "per-episode worst margins and fractions of the episode in violation (median change tonight − "
        "baseline, in the margin's unit and in percentage points; one-sided p that tonight is worse): these show a shift even when every episode fails a "
        "requirement on both sides. **Margin gate**: a requirement whose paired worst margins are lower tonight (Wilcoxon one-sided p, Holm over the "
        "requirements, at α) by an effect (mean paired worsening over the baseline's interquartile range of worst margins) of at least "
     << FormatG(c.margin_effect, 3) << " is a regression too.\n\n";
  md << "| row | baseline k/n | tonight k/n | rate (base → tonight) | p_> | p two-sided | p_> Holm | "
        "verdict | worst margin (base → tonight) | Δ worst | McNemar b/c, p_> | paired worst margin: "
        "median Δ, p worse | paired share of the episode in violation: median Δ, p worse |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : c.rows) {
    md << "| " << (r.kind == "requirement" ? r.label : "impulse " + r.label) << " | " << r.k_base
       << " / " << r.n_base << " | " << r.k_new << " / " << r.n_new << " | "
       << Rate(r.k_base, r.n_base) << " → " << Rate(r.k_new, r.n_new) << " | "
       << FormatProbability(r.fisher.p_greater) << " | " << FormatProbability(r.fisher.p_two_sided)
       << " | " << FormatProbability(r.p_holm) << " | " << (r.regression ? "**REGRESSION**" : "ok")
       << " | ";
    if (r.kind == "requirement")
      md << MarginText(r.worst_base, r.unit) << " → " << MarginText(r.worst_new, r.unit) << " | "
         << DeltaText(r) << " | ";
    else
      md << "— | — | ";
    if (r.mcnemar)
      md << r.mcnemar->b << "/" << r.mcnemar->c << ", " << FormatProbability(r.mcnemar->p_greater);
    else
      md << "—";
    md << " | " << ShiftText(r.margin_shift, r.unit) << " | " << ShiftText(r.violation_shift, "%") << " |\n";
  }
  md << "\n" << (c.regression ? "**REGRESSION** at α = " : "No significant regression at α = ")
     << FormatG(c.alpha, 4) << ".\n";
  if (c.regression)
    md << "Caught by: " << (c.rate_regression ? "the failure-rate gate" : "")
       << (c.rate_regression && c.margin_regression ? " and " : "") << (c.margin_regression ? "the margin gate" : "") << ".\n";
  for (const auto& r : c.rows)
    if (r.margin_regression)
      md << "- margin gate: " << r.label << ", median worst margin " << ShiftText(r.margin_shift, r.unit)
         << ", effect " << FormatG(r.margin_effect, 3) << ", Holm p " << FormatProbability(r.p_holm_margin) << "\n";
  for (const auto& r : c.rows) {
    if (r.newly_failing.empty()) continue;
    md << "\n## " << r.label << ": " << r.newly_failing.size()
       << " episodes fail now that passed in the baseline\n\n";
    for (std::size_t i = 0; i < r.newly_failing.size() && i < list_limit; ++i)
      md << "- `" << ReplayCommand(c.tonight_db, r.newly_failing[i]) << "`\n";
    if (r.newly_failing.size() > list_limit)
      md << "- … and " << r.newly_failing.size() - list_limit << " more (compare.md lists them)\n";
  }
  return md.str();
}

std::string CompareHtml(const Comparison& c) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof compare: "
    << XmlEscape(c.tonight.campaign) << "</title>\n<style>\n"
       "body { font-family: -apple-system, \"Segoe UI\", Helvetica, Arial, sans-serif; margin: 24px auto; max-width: 1100px; color: #222; }\n"
       "table { border-collapse: collapse; font-size: 13px; margin: 8px 0; }\n"
       "td, th { border: 1px solid #ccc; padding: 3px 7px; text-align: left; }\n"
       "th { background: #f3f3f3; } .fail { color: #b00020; font-weight: bold; } .pass { color: #1b7f3b; }\n"
       "code { background: #f5f5f5; padding: 1px 4px; font-size: 12px; } figcaption { font-size: 12px; color: #555; }\n"
       "</style></head><body>\n";
  h << "<h1>gaitproof compare: " << XmlEscape(c.tonight.campaign) << "</h1>\n";
  h << "<p class=\"" << (c.regression ? "fail\">REGRESSION" : "pass\">No significant regression")
    << " at α = " << FormatG(c.alpha, 4) << " (failure-rate gate: Fisher one-sided, Holm over " << c.rows.size()
    << " rows: " << (c.rate_regression ? "REGRESSION" : "ok") << "; margin gate: paired worst margins, Wilcoxon one-sided, Holm, effect ≥ "
    << FormatG(c.margin_effect, 3) << ": " << (c.margin_regression ? "REGRESSION" : "ok") << ").</p>\n";
  h << "<table><tr><th></th><th>baseline</th><th>tonight</th></tr>\n";
  auto row2 = [&](const std::string& k, const std::string& a, const std::string& b) {
    h << "<tr><th>" << XmlEscape(k) << "</th><td>" << a << "</td><td>" << b << "</td></tr>\n";
  };
  row2("source", "<code>" + XmlEscape(c.baseline.source) + "</code>", "<code>" + XmlEscape(c.tonight.source) + "</code>");
  row2("config hash", "<code>" + XmlEscape(c.baseline.config_hash) + "</code>", "<code>" + XmlEscape(c.tonight.config_hash) + "</code>");
  row2("code version", XmlEscape(c.baseline.code_version), XmlEscape(c.tonight.code_version));
  row2("controller", "<code>" + XmlEscape(c.baseline.controller.dump()) + "</code>",
       "<code>" + XmlEscape(c.tonight.controller.dump()) + "</code>");
  row2("robot.limits", "<code>" + XmlEscape(c.baseline.robot_limits.dump()) + "</code>",
       "<code>" + XmlEscape(c.tonight.robot_limits.dump()) + "</code>");
  row2("episodes", std::to_string(c.baseline.indices.size()), std::to_string(c.tonight.indices.size()));
  row2("falls", std::to_string(c.baseline.falls), std::to_string(c.tonight.falls));
  h << "</table>\n<p>Same world <code>" << XmlEscape(WorldHash(c.tonight.protocol)) << "</code>; "
    << c.shared_episodes << " paired episodes (same seed and index).</p>\n";
  if (!c.allowed_differences.empty()) {
    h << "<p>System under test changed (baseline vs tonight):</p><ul>\n";
    for (const auto& d : c.allowed_differences) h << "<li><code>" << XmlEscape(d) << "</code></li>\n";
    h << "</ul>\n";
  }

  h << "<table><tr><th>row</th><th>baseline k/n</th><th>tonight k/n</th><th>p_&gt;</th><th>p two-sided</th>"
       "<th>p_&gt; Holm</th><th>verdict</th><th>worst margin base → tonight</th><th>McNemar b/c, p_&gt;</th>"
       "<th>paired worst margin: median Δ, p worse</th><th>paired share of the episode in violation: median Δ, p worse</th></tr>\n";
  for (const auto& r : c.rows) {
    h << "<tr><td>" << XmlEscape(r.kind == "requirement" ? r.label : "impulse " + r.label) << "</td><td>"
      << r.k_base << " / " << r.n_base << "</td><td>" << r.k_new << " / " << r.n_new << "</td><td>"
      << FormatProbability(r.fisher.p_greater) << "</td><td>" << FormatProbability(r.fisher.p_two_sided)
      << "</td><td>" << FormatProbability(r.p_holm) << "</td><td>"
      << (r.regression ? "<span class=\"fail\">REGRESSION</span>" : "ok") << "</td><td>"
      << (r.kind == "requirement"
              ? XmlEscape(MarginText(r.worst_base, r.unit) + " → " + MarginText(r.worst_new, r.unit))
              : "—")
      << "</td><td>"
      << (r.mcnemar ? std::to_string(r.mcnemar->b) + "/" + std::to_string(r.mcnemar->c) + ", " +
                          FormatProbability(r.mcnemar->p_greater)
                    : "—")
      << "</td><td>" << XmlEscape(ShiftText(r.margin_shift, r.unit)) << "</td><td>"
      << XmlEscape(ShiftText(r.violation_shift, "%")) << "</td></tr>\n";
  }
  h << "</table>\n";

  // Failure rate per impulse bin, both runs, with two-sided Clopper-Pearson intervals.
  std::vector<double> xb, rb, lb, hb, xt, rt, lt, ht;
  const double top = c.baseline.edges_Ns.empty() ? 1.0 : c.baseline.edges_Ns.back();
  const double shift = 0.08 * (c.baseline.edges_Ns.size() > 1 ? c.baseline.edges_Ns[1] - c.baseline.edges_Ns[0] : 0.1);
  for (const auto& b : c.baseline.bins) {
    const double mid = 0.5 * (b.lo_Ns + b.hi_Ns);
    if (b.n) {
      const auto ci = stats::ClopperPearsonInterval(b.k, b.n, c.baseline.confidence);
      xb.push_back(mid - shift);
      rb.push_back(100.0 * static_cast<double>(b.k) / static_cast<double>(b.n));
      lb.push_back(100.0 * ci.lo);
      hb.push_back(100.0 * ci.hi);
    }
  }
  for (const auto& r : c.rows) {
    if (r.kind != "impulse bin" || r.n_new == 0) continue;
    for (const auto& b : c.baseline.bins)
      if (BinLabel(b) == r.label) {
        const auto ci = stats::ClopperPearsonInterval(r.k_new, r.n_new, c.tonight.confidence);
        xt.push_back(0.5 * (b.lo_Ns + b.hi_Ns) + shift);
        rt.push_back(100.0 * static_cast<double>(r.k_new) / static_cast<double>(r.n_new));
        lt.push_back(100.0 * ci.lo);
        ht.push_back(100.0 * ci.hi);
      }
  }
  SvgPlot p("Failure rate per impulse bin", {0.0, top, "push impulse |J| = |F|·Δt (N·s)"},
            {0.0, 105.0, "episodes felled by a push of the bin (%)"}, 760, 360);
  for (std::size_t i = 0; i < xb.size(); ++i)
    p.Rect(xb[i] - 0.25 * shift, lb[i], xb[i] + 0.25 * shift, hb[i], "#4c78a8", "none", "", 0.35);
  for (std::size_t i = 0; i < xt.size(); ++i)
    p.Rect(xt[i] - 0.25 * shift, lt[i], xt[i] + 0.25 * shift, ht[i], "#d62728", "none", "", 0.35);
  p.Points(xb, rb, "#4c78a8", "baseline", 3.5);
  p.Points(xt, rt, "#d62728", "tonight", 3.5);
  p.Legend(FormatG(100.0 * c.tonight.confidence, 4) + " % Clopper-Pearson intervals", "#888888", "band");
  h << "<figure>" << p.Render() << "<figcaption>Bins of the baseline (" << c.baseline.bins.size()
    << "); an episode is in a bin when it received a push of that impulse, and fails there when "
       "its fall is attributed to such a push.</figcaption></figure>\n";

  for (const auto& r : c.rows) {
    if (r.newly_failing.empty()) continue;
    h << "<h2>" << XmlEscape(r.label) << ": " << r.newly_failing.size()
      << " episodes fail now that passed in the baseline</h2>\n<ul>\n";
    for (std::size_t i = 0; i < r.newly_failing.size() && i < 200; ++i)
      h << "<li><code>" << XmlEscape(ReplayCommand(c.tonight_db, r.newly_failing[i])) << "</code></li>\n";
    if (r.newly_failing.size() > 200) h << "<li>… and " << r.newly_failing.size() - 200 << " more (compare.md)</li>\n";
    h << "</ul>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

nlohmann::json CompareJson(const Comparison& c) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"format", "gaitproof-compare-1"},
                      {"campaign", c.tonight.campaign},
                      {"baseline", c.baseline.source},
                      {"tonight", c.tonight.source},
                      {"world_hash", WorldHash(c.tonight.protocol)},
                      {"alpha", c.alpha},
                      {"margin_effect", c.margin_effect},
                      {"shared_episodes", c.shared_episodes},
                      {"changed_keys", c.changed_keys},
                      {"allowed_differences", c.allowed_differences},
                      {"gates", {{"failure_rate", c.rate_regression}, {"margin", c.margin_regression}}},
                      {"regression", c.regression},
                      {"rows", nlohmann::json::array()}};
  for (const auto& r : c.rows) {
    nlohmann::json row = {{"kind", r.kind}, {"label", r.label}, {"k_base", r.k_base}, {"n_base", r.n_base},
                          {"k_new", r.k_new}, {"n_new", r.n_new}, {"p_greater", num(r.fisher.p_greater)},
                          {"p_holm", num(r.p_holm)}, {"regression", r.regression}};
    if (r.margin_shift) {
      row["margin"] = {{"pairs", r.margin_shift->pairs}, {"median_change", num(r.margin_shift->median_change)},
                       {"mean_change", num(r.margin_shift->mean_change)},
                       {"p_worse", num(r.margin_shift->test.p_greater)}, {"p_holm", num(r.p_holm_margin)},
                       {"effect", num(r.margin_effect)}, {"regression", r.margin_regression}};
    }
    j["rows"].push_back(std::move(row));
  }
  return j;
}

int RunCompare(const CompareOptions& options, std::ostream& out) {
  namespace fs = std::filesystem;
  const CompletenessPolicy policy{true, options.allow_incomplete, "compare"};
  if (IsSqliteFile(options.baseline)) CheckCompleteness(options.baseline, policy, out);
  CheckCompleteness(options.results_db, policy, out);
  const RunSide baseline = LoadBaseline(options.baseline);
  const CampaignAnalysis tonight = AnalyzeDatabase(options.results_db);
  RefuseSweep(tonight, "compare");
  const Comparison c = Compare(baseline, tonight, options.alpha, options.margin_effect);
  std::string dir = options.out_dir;
  if (dir.empty()) {
    const fs::path parent = fs::path(options.results_db).parent_path();
    dir = parent.empty() ? "." : parent.string();
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(dir + ": cannot create the output folder: " + ec.message());
  const std::string md = CompareMarkdown(c, 100000);
  const std::string html = CompareHtml(c);
  WriteFileAtomically((fs::path(dir) / "compare.md").string(), md);
  WriteFileAtomically((fs::path(dir) / "compare.html").string(), html);
  WriteFileAtomically((fs::path(dir) / "compare.json").string(), CompareJson(c).dump(1) + "\n");
  out << CompareMarkdown(c, 20);
  out << "\nwrote " << (fs::path(dir) / "compare.md").string() << " and "
      << (fs::path(dir) / "compare.html").string() << "\n";
  return c.regression ? 1 : 0;
}

}  // namespace gaitproof
