#include "report/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/config.h"
#include "core/error.h"
#include "report/io.h"
#include "report/svg.h"

namespace gaitproof {

namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

void Pair(bool fail_here, bool fail_ref, SweepRate* r) {
  ++r->pairs;
  if (fail_here && !fail_ref) ++r->worse;
  if (!fail_here && fail_ref) ++r->better;
}

void Finish(double confidence, SweepRate* r) {
  r->interval = stats::ClopperPearsonInterval(r->k, r->n, confidence);
  r->p_two_sided = stats::McNemarExact(r->worse, r->better).p_two_sided;
}

nlohmann::json RateJson(const SweepRate& r) {
  return {{"k", r.k}, {"n", r.n}, {"rate", r.n > 0 ? static_cast<double>(r.k) / static_cast<double>(r.n) : 0.0},
          {"interval", {r.interval.lo, r.interval.hi}},
          {"paired_with_reference", {{"pairs", r.pairs}, {"worse", r.worse}, {"better", r.better},
                                     {"mcnemar_p_two_sided", r.p_two_sided}}}};
}

std::string Percent(double p) { return FormatF(100.0 * p, 1) + " %"; }

}  // namespace

std::optional<SweepAnalysis> AnalyzeSweep(const CampaignAnalysis& a) {
  if (a.campaign.sweep.empty()) return std::nullopt;
  // Chosen episodes over a sweep's axes (a sensitivity study) are not its grid.
  if (a.kind != "sampled") return std::nullopt;
  const std::string origin = a.db_path + " (manifest)";
  SweepAnalysis s;
  s.campaign = a.manifest.campaign_name;
  s.confidence = a.confidence;
  for (const StoredSweepAxis& j : a.campaign.sweep) s.axes.push_back({j.name, j.paths, j.values, j.scale});
  s.episodes_per_point = a.campaign.episodes;
  if (s.episodes_per_point < 1) throw InputError(origin + ": the stored campaign has no episodes per point");
  std::int64_t n_points = 1;
  for (const auto& axis : s.axes) n_points *= static_cast<std::int64_t>(axis.values.size());

  // The reference: the point holding the campaign's own values.
  std::vector<std::optional<std::size_t>> own(s.axes.size());
  bool all_own = true;
  for (std::size_t k = 0; k < s.axes.size(); ++k) {
    const std::optional<double>& v = a.campaign.sweep[k].own_value;
    if (v)
      for (std::size_t m = 0; m < s.axes[k].values.size(); ++m)
        if (s.axes[k].values[m] == *v) own[k] = m;
    all_own = all_own && own[k].has_value();
  }
  if (all_own) {
    std::int64_t p = 0;
    for (std::size_t k = 0; k < s.axes.size(); ++k)
      p = p * static_cast<std::int64_t>(s.axes[k].values.size()) + static_cast<std::int64_t>(*own[k]);
    s.reference_point = p;
    s.reference_is_campaign = true;
  }

  for (const auto& r : a.requirements) s.requirement_ids.push_back(r.target.id);
  s.points.resize(static_cast<std::size_t>(n_points));
  for (std::int64_t p = 0; p < n_points; ++p) {
    SweepPointResult& pt = s.points[static_cast<std::size_t>(p)];
    pt.point = p;
    pt.values.assign(s.axes.size(), 0.0);
    std::int64_t rest = p;
    for (std::size_t k = s.axes.size(); k-- > 0;) {
      const auto m = static_cast<std::int64_t>(s.axes[k].values.size());
      pt.values[k] = s.axes[k].values[static_cast<std::size_t>(rest % m)];
      rest /= m;
    }
    pt.requirements.resize(a.requirements.size());
  }
  // Episodes by (point, episode) for the pairing.
  const std::int64_t E = s.episodes_per_point;
  std::map<std::int64_t, const EpisodeDigest*> by_index;
  for (const auto& e : a.episodes) {
    if (e.index < 0 || e.index >= n_points * E) continue;
    by_index[e.index] = &e;
    SweepPointResult& pt = s.points[static_cast<std::size_t>(e.index / E)];
    ++pt.falls.n;
    if (!e.survived) ++pt.falls.k;
    for (std::size_t r = 0; r < a.requirements.size(); ++r) {
      ++pt.requirements[r].n;
      if (r < e.outcomes.size() && e.outcomes[r].failed) ++pt.requirements[r].k;
    }
  }
  for (auto& pt : s.points) {
    for (std::int64_t i = 0; i < E; ++i) {
      const auto here = by_index.find(pt.point * E + i);
      const auto ref = by_index.find(s.reference_point * E + i);
      if (here == by_index.end() || ref == by_index.end()) continue;
      Pair(!here->second->survived, !ref->second->survived, &pt.falls);
      for (std::size_t r = 0; r < a.requirements.size(); ++r) {
        const bool f_here = r < here->second->outcomes.size() && here->second->outcomes[r].failed;
        const bool f_ref = r < ref->second->outcomes.size() && ref->second->outcomes[r].failed;
        Pair(f_here, f_ref, &pt.requirements[r]);
      }
    }
    Finish(s.confidence, &pt.falls);
    for (auto& r : pt.requirements) Finish(s.confidence, &r);
  }
  return s;
}

nlohmann::json SweepJson(const SweepAnalysis& s) {
  nlohmann::json j;
  j["campaign"] = s.campaign;
  j["episodes_per_point"] = s.episodes_per_point;
  j["confidence"] = s.confidence;
  j["interval"] = "two-sided exact Clopper-Pearson at the requirement set's confidence";
  j["paired_test"] = "McNemar exact, two-sided, on the episodes present at the point and at the reference point";
  j["reference_point"] = s.reference_point;
  j["reference"] = s.reference_is_campaign ? "the campaign's own values" : "the first point (the campaign's own values are not on the grid)";
  j["axes"] = nlohmann::json::array();
  for (const auto& a : s.axes)
    j["axes"].push_back({{"name", a.name}, {"paths", a.paths}, {"values", a.values}, {"scale", a.scale}});
  j["points"] = nlohmann::json::array();
  for (const auto& pt : s.points) {
    nlohmann::json p;
    p["point"] = pt.point;
    p["values"] = nlohmann::json::object();
    for (std::size_t k = 0; k < s.axes.size(); ++k) p["values"][s.axes[k].name] = pt.values[k];
    p["episodes"] = pt.falls.n;
    p["survived"] = pt.falls.n - pt.falls.k;
    p["survival"] = pt.falls.n > 0 ? static_cast<double>(pt.falls.n - pt.falls.k) / static_cast<double>(pt.falls.n) : 0.0;
    p["survival_interval"] = {1.0 - pt.falls.interval.hi, 1.0 - pt.falls.interval.lo};
    p["not_surviving"] = RateJson(pt.falls);
    p["requirements"] = nlohmann::json::object();
    for (std::size_t r = 0; r < s.requirement_ids.size(); ++r)
      p["requirements"][s.requirement_ids[r]] = RateJson(pt.requirements[r]);
    j["points"].push_back(std::move(p));
  }
  return j;
}

std::string SweepHtml(const SweepAnalysis& s) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof sweep: "
    << XmlEscape(s.campaign) << "</title>\n<style>" << PageCss() << "</style></head><body>\n<h1>Sweep: "
    << XmlEscape(s.campaign) << "</h1>\n";
  h << "<p>" << s.points.size() << " points, " << s.episodes_per_point
    << " episodes each; every point ran the same episodes (the same random streams), so two points compare "
       "episode by episode. Bands and intervals: two-sided exact Clopper-Pearson at "
    << FormatG(100.0 * s.confidence, 3) << " %. Paired test against the reference point ("
    << (s.reference_is_campaign ? "the campaign's own values" : "the first point") << "): McNemar exact, two-sided.</p>\n";
  h << "<table><tr><th>axis</th><th>sets</th><th>values</th></tr>\n";
  for (const auto& a : s.axes) {
    std::string paths, values;
    for (const auto& p : a.paths) paths += (paths.empty() ? "" : ", ") + p;
    for (double v : a.values) values += (values.empty() ? "" : ", ") + FormatG(v, 6);
    h << "<tr><td>" << XmlEscape(a.name) << "</td><td><code>" << XmlEscape(paths) << "</code>"
      << (a.scale ? " (factors of the campaign's values)" : "") << "</td><td>" << values << "</td></tr>\n";
  }
  h << "</table>\n";

  // One figure per axis: survival and each requirement's failure rate against it, one series per
  // combination of the other axes' values (the reference's combination when there are many).
  for (std::size_t k = 0; k < s.axes.size(); ++k) {
    std::map<std::vector<double>, std::vector<const SweepPointResult*>> series;
    const SweepPointResult& ref = s.points[static_cast<std::size_t>(s.reference_point)];
    for (const auto& pt : s.points) {
      std::vector<double> others;
      for (std::size_t m = 0; m < s.axes.size(); ++m)
        if (m != k) others.push_back(pt.values[m]);
      series[others].push_back(&pt);
    }
    if (series.size() > 6) {
      std::vector<double> ref_others;
      for (std::size_t m = 0; m < s.axes.size(); ++m)
        if (m != k) ref_others.push_back(ref.values[m]);
      const auto keep = series[ref_others];
      series.clear();
      series[ref_others] = keep;
    }
    auto label_of = [&](const std::vector<double>& others) {
      std::string l;
      std::size_t o = 0;
      for (std::size_t m = 0; m < s.axes.size(); ++m)
        if (m != k) l += (l.empty() ? "" : ", ") + s.axes[m].name + " = " + FormatG(others[o++], 4);
      return l;
    };
    double xlo = s.axes[k].values.front(), xhi = xlo;
    ExpandToFit(s.axes[k].values, &xlo, &xhi);
    {
      SvgPlot plot("survival against " + s.axes[k].name, {xlo, xhi, s.axes[k].name}, {0.0, 1.0, "survival (fraction of episodes)"});
      std::size_t c = 0;
      for (const auto& [others, pts] : series) {
        std::vector<const SweepPointResult*> sorted = pts;
        std::sort(sorted.begin(), sorted.end(), [&](auto* a, auto* b) { return a->values[k] < b->values[k]; });
        std::vector<double> x, y, lo, hi;
        for (const auto* pt : sorted) {
          if (pt->falls.n == 0) continue;
          x.push_back(pt->values[k]);
          y.push_back(1.0 - static_cast<double>(pt->falls.k) / static_cast<double>(pt->falls.n));
          lo.push_back(1.0 - pt->falls.interval.hi);
          hi.push_back(1.0 - pt->falls.interval.lo);
        }
        const std::string color = kPalette[c++ % 8];
        const std::string l = series.size() > 1 ? label_of(others) : "survival";
        plot.Band(x, lo, hi, color, "", 0.18);
        plot.Line(x, y, color, l);
        plot.Points(x, y, color);
      }
      if (s.reference_is_campaign) plot.VLine(ref.values[k], "#777", "the campaign's value");
      h << plot.Render() << "\n";
    }
    {
      SvgPlot plot("requirement failure rates against " + s.axes[k].name, {xlo, xhi, s.axes[k].name},
                   {0.0, 1.0, "failure rate (fraction of episodes)"});
      const auto& pts0 = series.begin()->second;
      std::vector<const SweepPointResult*> sorted = pts0;
      std::sort(sorted.begin(), sorted.end(), [&](auto* a, auto* b) { return a->values[k] < b->values[k]; });
      for (std::size_t r = 0; r < s.requirement_ids.size(); ++r) {
        std::vector<double> x, y, lo, hi;
        for (const auto* pt : sorted) {
          const SweepRate& q = pt->requirements[r];
          if (q.n == 0) continue;
          x.push_back(pt->values[k]);
          y.push_back(static_cast<double>(q.k) / static_cast<double>(q.n));
          lo.push_back(q.interval.lo);
          hi.push_back(q.interval.hi);
        }
        const std::string color = kPalette[r % 8];
        plot.Band(x, lo, hi, color, "", 0.15);
        plot.Line(x, y, color, s.requirement_ids[r]);
        plot.Points(x, y, color);
      }
      if (series.size() > 1) plot.Note(label_of(series.begin()->first));
      h << plot.Render() << "\n";
    }
  }

  h << "<h2>Points</h2>\n<table><tr><th>point</th>";
  for (const auto& a : s.axes) h << "<th>" << XmlEscape(a.name) << "</th>";
  h << "<th>episodes</th><th>survival [interval]</th><th>paired with the reference: lost / saved, McNemar p</th>";
  for (const auto& id : s.requirement_ids) h << "<th>" << XmlEscape(id) << " fails</th>";
  h << "</tr>\n";
  for (const auto& pt : s.points) {
    const bool is_ref = pt.point == s.reference_point;
    h << "<tr><td>" << pt.point << (is_ref ? " (reference)" : "") << "</td>";
    for (double v : pt.values) h << "<td>" << FormatG(v, 6) << "</td>";
    const double surv = pt.falls.n > 0 ? 1.0 - static_cast<double>(pt.falls.k) / static_cast<double>(pt.falls.n) : 0.0;
    h << "<td>" << pt.falls.n << "</td><td>" << Percent(surv) << " [" << Percent(1.0 - pt.falls.interval.hi) << ", "
      << Percent(1.0 - pt.falls.interval.lo) << "]</td><td>";
    if (is_ref)
      h << "—";
    else
      h << pt.falls.worse << " / " << pt.falls.better << " of " << pt.falls.pairs << ", p = " << FormatG(pt.falls.p_two_sided, 3);
    h << "</td>";
    for (const auto& q : pt.requirements) {
      h << "<td>" << q.k << " / " << q.n;
      if (!is_ref && (q.worse > 0 || q.better > 0)) h << " (+" << q.worse << " −" << q.better << ")";
      h << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<p>lost: episodes that survive at the reference point and not at this point; saved: the reverse. "
       "(+b −c) beside a requirement: episodes newly failing it / no longer failing it against the reference.</p>\n"
       "</body></html>\n";
  return h.str();
}

void RefuseSweep(const CampaignAnalysis& a, const std::string& command) {
  if (a.campaign.sweep.empty()) return;
  std::int64_t points = 1;
  for (const StoredSweepAxis& axis : a.campaign.sweep) points *= static_cast<std::int64_t>(axis.values.size());
  if (a.kind != "sampled")
    throw InputError(a.db_path + ": episodes of '" + a.kind + "' at parameter values varied over the campaign's sweep axes (campaign '" +
                     a.manifest.campaign_name + "'); " + command + " judges one campaign at fixed parameters");
  throw InputError(a.db_path + ": a sweep of " + std::to_string(points) + " points (campaign '" + a.manifest.campaign_name +
                   "'); " + command +
                   " judges one campaign, and the points pooled are none of them. `gaitproof report` compares the points "
                   "(sweep.html); to certify or compare one point, run the campaign at that point without the sweep");
}

std::string WriteSweepReport(const CampaignAnalysis& a, const std::string& dir) {
  const std::optional<SweepAnalysis> s = AnalyzeSweep(a);
  if (!s) return {};
  const std::string json = SweepJson(*s).dump(2) + "\n";
  const std::string html = SweepHtml(*s);
  const std::filesystem::path d(dir);
  WriteFileAtomically((d / "sweep.json").string(), json);
  WriteFileAtomically((d / "sweep.html").string(), html);
  return (d / "sweep.html").string();
}

}  // namespace gaitproof
