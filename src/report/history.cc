#include "report/history.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "core/error.h"
#include "report/completeness.h"
#include "report/sweep_report.h"
#include "report/io.h"
#include "report/svg.h"
#include "report/world.h"

namespace gaitproof {

namespace {

constexpr const char* kSurvivalColor = "#4c78a8";
constexpr const char* kFlagColor = "#d62728";
constexpr const char* kBetterColor = "#2ca02c";
constexpr const char* kReqColors[] = {"#ff7f0e", "#9467bd", "#8c564b", "#17becf", "#e377c2", "#bcbd22"};
constexpr std::size_t kListLimit = 50;

std::string Esc(const std::string& s) { return XmlEscape(s); }

/// At most this many replay pages per campaign and night: the newly failing episodes first, then
/// the failure-age table's (oldest first). A page costs a replay and about 1.2 MB.
constexpr std::size_t kMaxLinkedPages = 20;

/// " <a>replay page</a>" for `episode` while the campaign's pages are under kMaxLinkedPages (or
/// the episode is linked already), else nothing.
std::string PageLink(ReplayLinks* links, std::int64_t episode) {
  if (!links) return {};
  const auto& e = links->episodes();
  if (e.size() >= kMaxLinkedPages && std::find(e.begin(), e.end(), episode) == e.end()) return {};
  return " " + links->Link(episode, "replay page");
}

std::string ReplayCommand(const std::string& db, std::int64_t i) {
  return "gaitproof replay " + db + " --episode " + std::to_string(i) + " --trace episode_" +
         std::to_string(i) + ".csv";
}

std::string UtcNowText() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// A summary field the report needs; InputError naming the history, the build and the key.
const nlohmann::json& Need(const HistoryEntry& e, const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw InputError("history build " + std::to_string(e.build) + ", campaign " + e.campaign +
                     ": summary has no '" + key + "' (a damaged history database)");
  return j[key];
}

std::int64_t Int(const HistoryEntry& e, const nlohmann::json& j, const char* key) {
  const auto& v = Need(e, j, key);
  if (!v.is_number_integer())
    throw InputError("history build " + std::to_string(e.build) + ", campaign " + e.campaign + ": '" + key +
                     "' is not an integer (a damaged history database)");
  return v.get<std::int64_t>();
}

std::vector<std::int64_t> Indices(const HistoryEntry& e, const nlohmann::json& j, const char* key) {
  const auto& v = Need(e, j, key);
  if (!v.is_array())
    throw InputError("history build " + std::to_string(e.build) + ", campaign " + e.campaign + ": '" + key +
                     "' is not an array (a damaged history database)");
  std::vector<std::int64_t> out;
  for (const auto& x : v) {
    if (!x.is_number_integer())
      throw InputError("history build " + std::to_string(e.build) + ", campaign " + e.campaign + ": '" + key +
                       "' holds a non-integer (a damaged history database)");
    out.push_back(x.get<std::int64_t>());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// k of n for a row: "survival" counts the episodes that did not survive.
struct Counts {
  std::string label;
  std::int64_t k{0}, n{0};
  std::vector<std::int64_t> failing;
};

std::vector<Counts> CountsOf(const HistoryEntry& e) {
  std::vector<Counts> out;
  const auto& s = e.summary;
  Counts surv;
  surv.label = "survival";
  surv.n = Int(e, s, "episodes");
  surv.k = surv.n - Int(e, s, "survived");
  surv.failing = Indices(e, s, "not_survived");
  out.push_back(surv);
  const auto& reqs = Need(e, s, "requirements");
  if (!reqs.is_array()) throw InputError("history build " + std::to_string(e.build) + ": 'requirements' is not an array");
  for (const auto& r : reqs) {
    Counts c;
    const auto& id = Need(e, r, "id");
    c.label = id.is_string() ? id.get<std::string>() : id.dump();
    c.k = Int(e, r, "k");
    c.n = Int(e, r, "n");
    c.failing = Indices(e, r, "failing");
    out.push_back(std::move(c));
  }
  return out;
}

std::string Str(const nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j[key].is_string()) return j[key].get<std::string>();
  if (j.is_object() && j.contains(key)) return j[key].dump();
  return "";
}

std::string Rate(std::int64_t k, std::int64_t n) {
  if (n == 0) return "—";
  return FormatG(100.0 * static_cast<double>(k) / static_cast<double>(n), 3) + " %";
}

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

/// Both runs meet the same world (seed aside). Summaries recorded before the world hash compare
/// their whole protocols, as they always did.
bool SameWorld(const nlohmann::json& a, const nlohmann::json& b) {
  const char* world = "world_hash_without_seed";
  if (a.contains(world) && b.contains(world)) return Str(a, world) == Str(b, world);
  return Str(a, "protocol_hash_without_seed") == Str(b, "protocol_hash_without_seed");
}

}  // namespace

nlohmann::json HistorySummary(const CampaignAnalysis& a, double episode_time_s) {
  nlohmann::json protocol = ProtocolOf(a.campaign);
  protocol.erase("seed");
  nlohmann::json s = {{"campaign", a.manifest.campaign_name},
                      {"plant", a.campaign.plant},
                      {"seed", a.manifest.seed},
                      {"planned", a.manifest.episodes},
                      {"episodes", a.n},
                      {"survived", a.survived},
                      {"falls", a.falls},
                      {"status", a.status_counts},
                      {"protocol_hash_without_seed", ProtocolHash(protocol)},
                      {"world_hash_without_seed", WorldHash(protocol)},
                      {"system_under_test", SystemUnderTestOf(protocol)},
                      {"controller", a.campaign.controller},
                      {"robot_limits", a.campaign.robot_limits},
                      {"episode_time_s", episode_time_s},
                      {"database", std::filesystem::absolute(a.db_path).lexically_normal().string()}};
  std::vector<std::int64_t> not_survived;
  for (const auto& e : a.episodes)
    if (!e.survived) not_survived.push_back(e.index);
  s["not_survived"] = not_survived;
  s["requirements"] = nlohmann::json::array();
  for (const auto& r : a.requirements) {
    s["requirements"].push_back({{"id", r.target.id},
                                 {"unit", r.unit},
                                 {"k", r.k},
                                 {"n", r.n},
                                 {"worst_margin", std::isfinite(r.worst_margin) ? nlohmann::json(r.worst_margin) : nlohmann::json(nullptr)},
                                 {"worst_episode", r.worst_episode ? nlohmann::json(*r.worst_episode) : nlohmann::json(nullptr)},
                                 {"decision", r.decision ? nlohmann::json(stats::DecisionName(*r.decision)) : nlohmann::json(nullptr)},
                                 {"failing", r.failing_episodes}});
  }
  return s;
}

std::vector<HistorySeries> AnalyzeHistory(const std::vector<HistoryEntry>& entries, double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw InputError("--alpha: expected a significance level in (0, 1)");
  std::map<std::string, HistorySeries> by_name;
  for (const auto& e : entries) {
    auto& s = by_name[e.campaign];
    s.campaign = e.campaign;
    HistoryPoint p;
    p.entry = e;
    s.points.push_back(std::move(p));
  }
  std::vector<HistorySeries> out;
  for (auto& [name, s] : by_name) {
    std::stable_sort(s.points.begin(), s.points.end(), [](const HistoryPoint& x, const HistoryPoint& y) {
      return x.entry.build != y.entry.build ? x.entry.build < y.entry.build : x.entry.run_created_utc < y.entry.run_created_utc;
    });
    std::vector<std::vector<Counts>> counts;
    for (const auto& p : s.points) counts.push_back(CountsOf(p.entry));
    for (std::size_t i = 1; i < s.points.size(); ++i) {
      HistoryPoint& p = s.points[i];
      const HistoryEntry& prev = s.points[i - 1].entry;
      const auto& cp = counts[i - 1];
      const auto& cn = counts[i];
      if (!SameWorld(prev.summary, p.entry.summary)) {
        p.not_comparable_reason = "the protocol changed (seed aside)";
        continue;
      }
      bool same_rows = cp.size() == cn.size();
      for (std::size_t r = 0; same_rows && r < cp.size(); ++r) same_rows = cp[r].label == cn[r].label;
      if (!same_rows) {
        p.not_comparable_reason = "the requirements changed";
        continue;
      }
      p.comparable = true;
      p.paired = Str(prev.summary, "seed") == Str(p.entry.summary, "seed");
      const std::int64_t shared_n = std::min(Int(prev, prev.summary, "episodes"), Int(p.entry, p.entry.summary, "episodes"));
      std::vector<double> worse, better;
      for (std::size_t r = 0; r < cn.size(); ++r) {
        HistoryRow row;
        row.label = cn[r].label;
        row.k_prev = cp[r].k;
        row.n_prev = cp[r].n;
        row.k = cn[r].k;
        row.n = cn[r].n;
        row.fisher = stats::FisherExact(row.k, row.n, row.k_prev, row.n_prev);
        if (p.paired) {
          // Sampled runs hold indices 0..n-1: the shared episodes are those below both counts.
          const std::set<std::int64_t> fp(cp[r].failing.begin(), cp[r].failing.end());
          const std::set<std::int64_t> fn(cn[r].failing.begin(), cn[r].failing.end());
          for (std::int64_t x : fn)
            if (x < shared_n && !fp.count(x)) row.newly_failing.push_back(x);
          for (std::int64_t x : fp)
            if (x < shared_n && !fn.count(x)) row.newly_passing.push_back(x);
          row.mcnemar = stats::McNemarExact(static_cast<std::int64_t>(row.newly_failing.size()),
                                            static_cast<std::int64_t>(row.newly_passing.size()));
        }
        worse.push_back(row.fisher.p_greater);
        better.push_back(row.fisher.p_less);
        p.rows.push_back(std::move(row));
      }
      const auto hw = stats::HolmAdjust(worse), hb = stats::HolmAdjust(better);
      for (std::size_t r = 0; r < p.rows.size(); ++r) {
        p.rows[r].p_holm_worse = hw[r];
        p.rows[r].p_holm_better = hb[r];
        p.regression = p.regression || hw[r] <= alpha;
        p.improved = p.improved || hb[r] <= alpha;
      }
    }
    for (const auto& p : s.points) {
      if (p.regression) s.regression_since = p.entry.build;
      else if (p.improved) s.regression_since.reset();
    }
    // Failure age of each episode failing in the latest build.
    if (!s.points.empty()) {
      const std::size_t last = s.points.size() - 1;
      for (std::size_t r = 0; r < counts[last].size(); ++r) {
        for (std::int64_t x : counts[last][r].failing) {
          std::size_t j = last;
          while (j > 0 && s.points[j].comparable && s.points[j].paired &&
                 std::binary_search(counts[j - 1][r].failing.begin(), counts[j - 1][r].failing.end(), x))
            --j;
          s.ages.push_back({counts[last][r].label, x, s.points[j].entry.build, static_cast<std::int64_t>(last - j + 1)});
        }
      }
      std::stable_sort(s.ages.begin(), s.ages.end(), [](const FailureAge& a, const FailureAge& b) { return a.builds > b.builds; });
    }
    out.push_back(std::move(s));
  }
  return out;
}

nlohmann::json NightlyJson(const std::vector<HistorySeries>& series, double alpha) {
  nlohmann::json j = {{"format", "gaitproof-nightly-1"}, {"alpha", alpha}, {"campaigns", nlohmann::json::array()}};
  for (const auto& s : series) {
    nlohmann::json c = {{"campaign", s.campaign},
                        {"builds", s.points.size()},
                        {"regression_since", s.regression_since ? nlohmann::json(*s.regression_since) : nlohmann::json(nullptr)}};
    nlohmann::json flagged = nlohmann::json::array(), improved = nlohmann::json::array();
    for (const auto& p : s.points) {
      if (p.regression) flagged.push_back(p.entry.build);
      if (p.improved) improved.push_back(p.entry.build);
    }
    c["flagged_builds"] = flagged;
    c["improved_builds"] = improved;
    if (!s.points.empty()) {
      const auto& p = s.points.back();
      c["latest"] = {{"build", p.entry.build}, {"code_version", p.entry.code_version},
                     {"regression", p.regression}, {"comparable", p.comparable}, {"paired", p.paired},
                     {"database", Str(p.entry.summary, "database")}};
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& r : p.rows)
        rows.push_back({{"row", r.label}, {"k_prev", r.k_prev}, {"n_prev", r.n_prev}, {"k", r.k}, {"n", r.n},
                        {"p_worse", r.fisher.p_greater}, {"p_holm_worse", r.p_holm_worse},
                        {"newly_failing", r.newly_failing}, {"newly_passing", r.newly_passing}});
      c["latest"]["rows"] = rows;
    }
    nlohmann::json ages = nlohmann::json::array();
    for (const auto& a : s.ages)
      ages.push_back({{"requirement", a.requirement}, {"episode", a.episode}, {"since_build", a.since_build}, {"builds", a.builds}});
    c["failure_ages"] = ages;
    j["campaigns"].push_back(std::move(c));
  }
  return j;
}

namespace {


/// The builds of a series a page shows, their counts and the build axis.
struct SeriesView {
  std::vector<const HistoryPoint*> pts;
  std::vector<std::vector<Counts>> counts;  ///< per shown build: survival, then each requirement
  double lo{0.0}, hi{0.0};                ///< the build axis
};

SeriesView ViewOf(const HistorySeries& s, std::int64_t builds_shown) {
  SeriesView v;
  const std::size_t first = s.points.size() > static_cast<std::size_t>(builds_shown) ? s.points.size() - static_cast<std::size_t>(builds_shown) : 0;
  for (std::size_t i = first; i < s.points.size(); ++i) v.pts.push_back(&s.points[i]);
  for (const auto* p : v.pts) v.counts.push_back(CountsOf(p->entry));
  const double b0 = static_cast<double>(v.pts.front()->entry.build), b1 = static_cast<double>(v.pts.back()->entry.build);
  v.lo = b0 - 0.5;
  v.hi = std::max(b1 + 0.5, b0 + 0.5);
  return v;
}

void SeriesHeader(const HistorySeries& s, const SeriesView& v, std::ostream& h) {
  const auto& pts = v.pts;
  const HistoryPoint& last = s.points.back();
  const std::string anchor = "c-" + std::to_string(std::hash<std::string>{}(s.campaign) % 1000000);
  h << "<h2 id=\"" << anchor << "\">" << Esc(s.campaign) << "</h2>\n";
  h << "<p>" << s.points.size() << " builds recorded, the last " << pts.size() << " shown. Latest: build "
    << last.entry.build << " (<code>" << Esc(last.entry.code_version) << "</code>, run " << Esc(last.entry.run_created_utc)
    << ", plant " << Esc(Str(last.entry.summary, "plant")) << ", seed " << Esc(Str(last.entry.summary, "seed")) << "). ";
  if (s.regression_since)
    h << "<span class=\"fail\">REGRESSION in effect since build " << *s.regression_since << "</span>";
  else
    h << "<span class=\"pass\">No regression in effect</span>";
  h << ".</p>\n";
}

/// Rates against build with Clopper-Pearson bands.
void SurvivalPlot(const SeriesView& v, std::ostream& h) {
  const auto& pts = v.pts;
  const auto& counts = v.counts;
  const double lo = v.lo, hi = v.hi;
  SvgPlot p("Survival per build", {lo, hi, "build"}, {0.0, 105.0, "episodes surviving (%)"}, 900, 300);
  p.WholeNumberX();
  std::vector<double> x, y, l, u;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Counts& c = counts[i][0];
    if (c.n == 0) continue;
    const auto ci = stats::ClopperPearsonInterval(c.n - c.k, c.n, 0.95);
    x.push_back(static_cast<double>(pts[i]->entry.build));
    y.push_back(100.0 * static_cast<double>(c.n - c.k) / static_cast<double>(c.n));
    l.push_back(100.0 * ci.lo);
    u.push_back(100.0 * ci.hi);
  }
  p.Band(x, l, u, kSurvivalColor, "95 % Clopper-Pearson interval");
  p.Line(x, y, kSurvivalColor, "survival");
  p.Points(x, y, kSurvivalColor);
  bool lf = true, lb = true;
  for (const auto* q : pts) {
    if (q->regression) { p.VLine(static_cast<double>(q->entry.build), kFlagColor, lf ? "flagged regression" : ""); lf = false; }
    if (q->improved) { p.VLine(static_cast<double>(q->entry.build), kBetterColor, lb ? "significant improvement" : ""); lb = false; }
  }
  h << Figure(p.Render(), "Survival (no fall, status ok) of each build's episodes with its two-sided 95 % exact "
                          "Clopper-Pearson interval; red lines: builds flagged against the build before them.");
}

void RequirementRatePlot(const SeriesView& v, std::ostream& h) {
  const auto& pts = v.pts;
  const auto& counts = v.counts;
  const double lo = v.lo, hi = v.hi;
  SvgPlot p("Failure rate per requirement and build", {lo, hi, "build"}, {0.0, 105.0, "episodes failing the requirement (%)"}, 900, 320);
  p.WholeNumberX();
  const std::size_t nreq = counts.front().size();
  for (std::size_t r = 1; r < nreq; ++r) {
    std::vector<double> x, y, l, u;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (counts[i].size() != nreq) continue;
      const Counts& c = counts[i][r];
      if (c.n == 0) continue;
      const auto ci = stats::ClopperPearsonInterval(c.k, c.n, 0.95);
      x.push_back(static_cast<double>(pts[i]->entry.build));
      y.push_back(100.0 * static_cast<double>(c.k) / static_cast<double>(c.n));
      l.push_back(100.0 * ci.lo);
      u.push_back(100.0 * ci.hi);
    }
    const std::string color = kReqColors[(r - 1) % (sizeof(kReqColors) / sizeof(*kReqColors))];
    p.Band(x, l, u, color, "", 0.15);
    p.Line(x, y, color, counts.front()[r].label);
    p.Points(x, y, color, "", 2.5);
  }
  for (const auto* q : pts)
    if (q->regression) p.VLine(static_cast<double>(q->entry.build), kFlagColor, "");
  p.Legend("95 % Clopper-Pearson intervals", "#888888", "band");
  h << Figure(p.Render(), "Each requirement's failure rate per build (an episode without a verdict counts as a failure), "
                          "with two-sided 95 % exact Clopper-Pearson bands.");
}

void RuntimePlot(const SeriesView& v, std::ostream& h) {
  const auto& pts = v.pts;
  const double lo = v.lo, hi = v.hi;
  std::vector<double> x, y;
  for (const auto* q : pts) {
    const auto& t = q->entry.summary.contains("episode_time_s") ? q->entry.summary["episode_time_s"] : nlohmann::json(nullptr);
    if (!t.is_number()) continue;
    x.push_back(static_cast<double>(q->entry.build));
    y.push_back(t.get<double>());
  }
  double y0 = 0.0, y1 = 0.0;
  ExpandToFit(y, &y0, &y1);
  y0 = std::min(0.0, y0);
  SvgPlot p("Runtime per build", {lo, hi, "build"}, {y0, y1, "summed episode wall time (s)"}, 900, 240);
  p.WholeNumberX();
  p.Line(x, y, "#555555", "episode time");
  p.Points(x, y, "#555555", "", 2.5);
  h << Figure(p.Render(), "The wall time of all of a build's episodes, summed (CPU seconds of simulation, not the run's elapsed time).");
}

/// A requirement's certification outcome in a build's cell: meets, FAILS (shown to exceed its
/// bound) or inconclusive, each styled apart; nothing for builds recorded before it was kept.
std::string DecisionCell(const nlohmann::json& req) {
  const std::string d = req.contains("decision") && req["decision"].is_string() ? req["decision"].get<std::string>() : "";
  if (d == "meets") return "; <span class=\"pass\">meets</span>";
  if (d == "fails") return "; <span class=\"fail\">FAILS</span>";
  if (d == "inconclusive") return "; <span class=\"open\">inconclusive</span>";
  return "";
}

/// One build's row of the builds table (`columns`: survival plus the requirements shown).
void BuildRow(const HistoryPoint& q, const std::vector<Counts>& c, std::size_t columns, std::ostream& h) {
  h << "<tr><td>" << q.entry.build << "</td><td><code>" << Esc(q.entry.code_version) << "</code></td><td>"
    << Esc(q.entry.run_created_utc) << "</td><td>" << Esc(Str(q.entry.summary, "seed")) << "</td><td>"
    << (c[0].n - c[0].k) << " / " << c[0].n << " (" << Rate(c[0].n - c[0].k, c[0].n) << ")</td>";
  const auto& reqs = q.entry.summary["requirements"];
  for (std::size_t r = 1; r < columns; ++r) {
    if (r >= c.size()) { h << "<td>—</td>"; continue; }
    const auto& wm = reqs[r - 1].contains("worst_margin") ? reqs[r - 1]["worst_margin"] : nlohmann::json(nullptr);
    h << "<td>" << c[r].k << " / " << c[r].n << ", "
      << (wm.is_number() ? FormatG(wm.get<double>(), 3) + " " + Esc(Str(reqs[r - 1], "unit")) : std::string("—"))
      << DecisionCell(reqs[r - 1]) << "</td>";
  }
  const auto& et = q.entry.summary.contains("episode_time_s") ? q.entry.summary["episode_time_s"] : nlohmann::json(nullptr);
  h << "<td>" << (et.is_number() ? FormatG(et.get<double>(), 3) : "—") << "</td><td>";
  if (!q.comparable) {
    h << (q.not_comparable_reason.empty() ? "first build" : "not compared: " + Esc(q.not_comparable_reason));
  } else {
    const HistoryRow* best = &q.rows.front();
    for (const auto& r : q.rows)
      if (r.p_holm_worse < best->p_holm_worse) best = &r;
    if (q.regression) h << "<span class=\"fail\">REGRESSION</span> ";
    else if (q.improved) h << "<span class=\"pass\">improved</span> ";
    else h << "ok ";
    h << Esc(best->label) << " " << best->k_prev << "/" << best->n_prev << " → " << best->k << "/" << best->n
      << ", Holm p " << FormatProbability(best->p_holm_worse);
    if (best->mcnemar) h << "; paired (same seed): McNemar " << best->mcnemar->b << "/" << best->mcnemar->c << ", p " << FormatProbability(best->mcnemar->p_greater);
    else h << "; fresh seed: not paired";
  }
  h << "</td></tr>\n";
}

/// The builds table, newest first.
void BuildsTable(const SeriesView& v, std::ostream& h) {
  h << "<table><tr><th>build</th><th>code version</th><th>run (UTC)</th><th>seed</th><th>survival</th>";
  for (std::size_t r = 1; r < v.counts.back().size(); ++r)
    h << "<th>" << Esc(v.counts.back()[r].label) << " k/n, worst margin; certification</th>";
  h << "<th>episode time (s)</th><th>against the build before (Fisher p_&gt;, Holm over the rows)</th></tr>\n";
  for (std::size_t ii = v.pts.size(); ii-- > 0;) BuildRow(*v.pts[ii], v.counts[ii], v.counts.back().size(), h);
  h << "</table>\n";
}

/// Flagged builds: the first build of each regression.
void RegressionList(const HistorySeries& s, double alpha, std::ostream& h) {
  std::vector<const HistoryPoint*> flagged;
  for (const auto& q : s.points)
    if (q.regression) flagged.push_back(&q);
  h << "<h3>Regressions</h3>\n";
  if (flagged.empty()) {
    h << "<p>No build was flagged (α = " << FormatG(alpha, 3) << ").</p>\n";
  } else {
    h << "<ul>\n";
    for (const auto* q : flagged) {
      h << "<li>build " << q->entry.build << " (<code>" << Esc(q->entry.code_version) << "</code>): first build of a regression on ";
      bool firstr = true;
      for (const auto& r : q->rows)
        if (r.p_holm_worse <= alpha) {
          h << (firstr ? "" : ", ") << Esc(r.label) << " (" << Rate(r.k_prev, r.n_prev) << " → " << Rate(r.k, r.n)
            << ", Holm p " << FormatProbability(r.p_holm_worse) << ")";
          firstr = false;
        }
      h << ". Database: <code>" << Esc(Str(q->entry.summary, "database")) << "</code></li>\n";
    }
    h << "</ul>\n";
  }
}

/// The latest build's newly failing and passing episodes.
void LatestChanges(const HistorySeries& s, ReplayLinks* links, std::ostream& h) {
  const HistoryPoint& last = s.points.back();
  h << "<h3>Latest build against the one before</h3>\n";
  const std::string db = Str(last.entry.summary, "database");
  if (!last.comparable) {
    h << "<p class=\"note\">" << (last.not_comparable_reason.empty() ? "The first build of this campaign." : "Not compared: " + Esc(last.not_comparable_reason) + ".") << "</p>\n";
  } else if (!last.paired) {
    h << "<p class=\"note\">The latest build ran another seed than the build before it: its episodes are other "
         "scenarios, so no episode is newly failing or passing; the rates are compared (above).</p>\n";
  } else {
    bool any = false;
    for (const auto& r : last.rows) {
      for (const auto* list : {&r.newly_failing, &r.newly_passing}) {
        if (list->empty()) continue;
        any = true;
        h << "<p><b>" << Esc(r.label) << "</b>: " << list->size() << " episodes newly "
          << (list == &r.newly_failing ? "failing" : "passing") << ":</p><ul>\n";
        for (std::size_t i = 0; i < list->size() && i < kListLimit; ++i) {
          h << "<li><code>" << Esc(ReplayCommand(db, (*list)[i])) << "</code>";
          if (list == &r.newly_failing) h << PageLink(links, (*list)[i]);
          h << "</li>\n";
        }
        if (list->size() > kListLimit) h << "<li>… and " << list->size() - kListLimit << " more (nightly.json)</li>\n";
        h << "</ul>\n";
      }
    }
    if (!any) h << "<p>No episode fails now that passed in the build before, nor the other way round.</p>\n";
  }
}

void FailureAges(const HistorySeries& s, ReplayLinks* links, std::ostream& h) {
  const std::string db = Str(s.points.back().entry.summary, "database");
  h << "<h3>Failure age</h3>\n";
  if (s.ages.empty()) {
    h << "<p>No episode fails in the latest build.</p>\n";
  } else {
    h << "<p>Since which build each episode failing in the latest build has failed without a break (over consecutive "
         "builds of the same seed and protocol; a fresh seed starts every age again). The oldest first:</p>\n"
         "<table><tr><th>requirement</th><th>episode</th><th>failing since build</th><th>builds</th><th>replay</th></tr>\n";
    for (std::size_t i = 0; i < s.ages.size() && i < kListLimit; ++i) {
      const auto& a = s.ages[i];
      h << "<tr><td>" << Esc(a.requirement) << "</td><td>" << a.episode << "</td><td>" << a.since_build << "</td><td>"
        << a.builds << "</td><td><code>" << Esc(ReplayCommand(db, a.episode)) << "</code>"
        << PageLink(links, a.episode) << "</td></tr>\n";
    }
    h << "</table>\n";
    if (s.ages.size() > kListLimit) h << "<p class=\"note\">… and " << s.ages.size() - kListLimit << " more (nightly.json).</p>\n";
  }
}

/// The dotted paths of the system-under-test keys that differ between two summaries.
std::vector<std::string> ChangedKeys(const nlohmann::json& before, const nlohmann::json& now) {
  std::vector<std::string> keys;
  for (const char* section : {"controller", "robot_limits", "system_under_test"}) {
    const nlohmann::json a = before.contains(section) ? before[section] : nlohmann::json(nullptr);
    const nlohmann::json b = now.contains(section) ? now[section] : nlohmann::json(nullptr);
    const std::string prefix = std::string(section) == "robot_limits" ? "robot.limits"
                               : std::string(section) == "controller" ? "controller" : "";
    for (const auto& line : DiffJson(a, b, 20)) {
      std::string path = line.substr(0, line.find(": "));
      if (path == "(root)") path = prefix;
      else if (!prefix.empty()) path = prefix + "." + path;
      keys.push_back(path);
    }
  }
  return keys;
}

/// The page's first lines: every campaign whose latest build regressed, the gate that caught
/// it, the rows it caught and what of the system under test changed.
void VerdictLead(const std::vector<HistorySeries>& series, double alpha, std::ostream& h) {
  std::size_t flagged = 0;
  for (const auto& s : series) flagged += s.points.back().regression ? 1 : 0;
  if (flagged == 0) {
    h << "<p class=\"pass\" id=\"verdict\">Nothing regressed: the latest build of each of the " << series.size()
      << " campaigns passes every gate against the build before it.</p>\n";
    return;
  }
  h << "<div id=\"verdict\"><p class=\"fail\">REGRESSED in " << flagged << " of " << series.size()
    << " campaigns (latest build against the build before):</p>\n<ul>\n";
  for (const auto& s : series) {
    const HistoryPoint& q = s.points.back();
    if (!q.regression) continue;
    h << "<li><b>" << Esc(s.campaign) << "</b>, build " << q.entry.build << ": caught by the failure-rate gate "
         "(Fisher one-sided, Holm, α = " << FormatG(alpha, 3) << ") on ";
    bool first = true;
    for (const auto& r : q.rows)
      if (r.p_holm_worse <= alpha) {
        h << (first ? "" : ", ") << Esc(r.label) << " " << Rate(r.k_prev, r.n_prev) << " → " << Rate(r.k, r.n)
          << " (Holm p " << FormatProbability(r.p_holm_worse) << ")";
        first = false;
      }
    const auto keys = ChangedKeys(s.points[s.points.size() - 2].entry.summary, q.entry.summary);
    h << ". System under test changed: ";
    if (keys.empty()) h << "no configured key (a change of code: <code>" << Esc(q.entry.code_version) << "</code>)";
    for (std::size_t i = 0; i < keys.size(); ++i) h << (i ? ", " : "") << "<code>" << Esc(keys[i]) << "</code>";
    h << ".</li>\n";
  }
  h << "</ul></div>\n";
}

/// The folder, relative to nightly.html, of a campaign's replay pages: replay/<name>, the name's
/// characters other than letters, digits, '-' and '_' replaced by '_'.
std::string CampaignReplayFolder(const std::string& campaign) {
  std::string slug;
  for (char c : campaign) slug += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return std::string(kReplayFolder) + "/" + (slug.empty() ? "_" : slug);
}

std::string SeriesHtml(const HistorySeries& s, double alpha, std::int64_t builds_shown, ReplayLinks* links,
                       const std::string& page_dir) {
  std::ostringstream h;
  const SeriesView v = ViewOf(s, builds_shown);
  SeriesHeader(s, v, h);
  SurvivalPlot(v, h);
  RequirementRatePlot(v, h);
  RuntimePlot(v, h);
  BuildsTable(v, h);
  RegressionList(s, alpha, h);
  LatestChanges(s, links, h);
  FailureAges(s, links, h);
  if (links) h << links->NoteHtml(page_dir);
  return h.str();
}

}  // namespace

std::string NightlyHtml(const std::vector<HistorySeries>& series, const std::string& history_path, double alpha,
                        std::int64_t builds_shown, std::vector<ReplayLinks>* links, const std::string& page_dir) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitproof nightly</title>\n<style>"
    << PageCss() << "</style></head><body>\n<h1>gaitproof nightly</h1>\n";
  VerdictLead(series, alpha, h);
  h << "<p>History <code>" << Esc(history_path) << "</code>: " << series.size() << " campaigns. Each build is compared "
       "with the build before it in its campaign: Fisher's exact one-sided test per row (survival and each requirement), "
       "Holm's adjustment over the rows, flagged at α = "
    << FormatG(alpha, 3) << " (the gate of <code>gaitproof compare</code>); builds of the same seed are paired and "
       "McNemar's exact test is reported beside it.</p>\n";
  h << "<table><tr><th>campaign</th><th>builds</th><th>latest build</th><th>survival</th><th>status</th></tr>\n";
  for (const auto& s : series) {
    const auto& p = s.points.back();
    const auto c = CountsOf(p.entry);
    h << "<tr><td><a href=\"#c-" << std::hash<std::string>{}(s.campaign) % 1000000 << "\">" << Esc(s.campaign)
      << "</a></td><td>" << s.points.size() << "</td><td>" << p.entry.build << "</td><td>" << Rate(c[0].n - c[0].k, c[0].n)
      << "</td><td>"
      << (s.regression_since ? "<span class=\"fail\">REGRESSION since build " + std::to_string(*s.regression_since) + "</span>"
                             : std::string("<span class=\"pass\">ok</span>"))
      << "</td></tr>\n";
  }
  h << "</table>\n";
  for (const auto& s : series) {
    ReplayLinks campaign_links(Str(s.points.back().entry.summary, "database"), "", CampaignReplayFolder(s.campaign));
    h << SeriesHtml(s, alpha, builds_shown, links ? &campaign_links : nullptr, page_dir);
    if (links && !campaign_links.empty()) links->push_back(std::move(campaign_links));
  }
  h << "</body></html>\n";
  return h.str();
}

int RunHistoryAppend(const HistoryAppendOptions& options, std::ostream& out) {
  if (options.results.empty()) throw InputError("history append: expected at least one results database");
  // Everything is read before anything is written.
  std::vector<HistoryEntry> entries;
  const std::string now = UtcNowText();
  for (const auto& db : options.results) {
    CheckCompleteness(db, {true, options.allow_incomplete, "history append"}, out);
    const CampaignAnalysis a = AnalyzeDatabase(db);
    RefuseSweep(a, "history append");
    double episode_time = 0.0;
    ResultStore::Open(db, true)->ForEach([&](const EpisodeResult& r) { episode_time += r.wall_time_s; });
    HistoryEntry e;
    e.campaign = a.manifest.campaign_name;
    e.config_hash = a.manifest.config_hash;
    e.code_version = a.manifest.code_version;
    e.run_created_utc = a.manifest.created_utc;
    e.appended_utc = now;
    e.source = db;
    e.summary = HistorySummary(a, episode_time);
    entries.push_back(std::move(e));
  }
  auto store = HistoryStore::Open(options.history_db, true);
  std::vector<std::string> skipped;
  const std::int64_t build = store->Append(entries, &skipped);
  for (const auto& s : skipped) out << "note: " << s << ", not recorded again\n";
  if (build) {
    out << "recorded build " << build << " in " << options.history_db << ":";
    for (const auto& e : entries)
      if (e.build == build) out << " " << e.campaign;
    out << "\n";
  }
  return 0;
}

int RunHistoryReport(const HistoryReportOptions& options, std::ostream& out) {
  namespace fs = std::filesystem;
  if (options.builds < 1) throw InputError("history report: --builds must be at least 1");
  const auto entries = HistoryStore::OpenReadOnly(options.history_db)->ReadAll();
  if (entries.empty()) throw InputError(options.history_db + ": the history holds no build yet");
  const auto series = AnalyzeHistory(entries, options.alpha);
  std::vector<ReplayLinks> links;
  const std::string html = NightlyHtml(series, options.history_db, options.alpha, options.builds,
                                       ReplayPagesAvailable() ? &links : nullptr, options.out_dir);
  const std::string json = NightlyJson(series, options.alpha).dump(2) + "\n";
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw RuntimeFailure(options.out_dir + ": cannot create the output folder: " + ec.message());
  // The pages first: a page that cannot be made stops the command before nightly.html links it.
  if (options.write_replay_pages) {
    if (!ReplayPagesAvailable()) out << "note: this build makes no replay pages (docs/replay.md §5)\n";
    for (const auto& l : links) {
      const fs::path folder = l.Folder(options.out_dir);
      fs::create_directories(folder.parent_path(), ec);  // OUT/replay; the page writer makes the rest
      if (ec) throw RuntimeFailure(folder.parent_path().string() + ": cannot create the folder: " + ec.message());
      options.write_replay_pages(l, folder.string());
    }
  }
  WriteFileAtomically((fs::path(options.out_dir) / "nightly.html").string(), html);
  WriteFileAtomically((fs::path(options.out_dir) / "nightly.json").string(), json);
  bool latest_flagged = false;
  for (const auto& s : series) {
    const auto& p = s.points.back();
    out << s.campaign << ": " << s.points.size() << " builds, latest build " << p.entry.build << ": "
        << (p.regression ? "REGRESSION against the build before" : (p.comparable ? "ok" : (p.not_comparable_reason.empty() ? "first build" : "not compared (" + p.not_comparable_reason + ")")));
    if (s.regression_since) out << "; regression in effect since build " << *s.regression_since;
    out << "\n";
    latest_flagged = latest_flagged || p.regression;
  }
  out << "wrote " << (fs::path(options.out_dir) / "nightly.html").string() << " and "
      << (fs::path(options.out_dir) / "nightly.json").string() << "\n";
  if (!options.write_replay_pages)
    for (const auto& l : links) out << "replay pages (linked from nightly.html): " << l.Command(options.out_dir) << "\n";
  return latest_flagged ? 1 : 0;
}

}  // namespace gaitproof
