#include "report/diff.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/plant_registry.h"
#include "core/plant_registry.h"
#include "report/completeness.h"
#include "report/sweep_report.h"
#include "report/io.h"
#include "report/replay_page.h"
#include "report/svg.h"

namespace gaitproof {

namespace {

constexpr const char* kAColor = "#1f77b4";
constexpr const char* kBColor = "#d62728";
constexpr const char* kPushColor = "#9467bd";
constexpr const char* kEventColor = "#2ca02c";
constexpr std::size_t kMaxTracePoints = 2000;
/// Triage groups drawn with an overlay figure.
constexpr std::size_t kMaxGroupFigures = 8;

std::string Esc(const std::string& s) { return XmlEscape(s); }

std::string ReplayCommand(const std::string& db, std::int64_t i) {
  return "gaitproof replay " + db + " --episode " + std::to_string(i) + " --trace episode_" +
         std::to_string(i) + ".csv";
}

std::string PlantOf(const CampaignAnalysis& a) { return a.campaign.plant.empty() ? "?" : a.campaign.plant; }

nlohmann::json LimitsOf(const CampaignAnalysis& a) {
  return a.campaign.robot_limits.is_null() ? nlohmann::json::object() : a.campaign.robot_limits;
}


bool AtBound(double x, double bound) { return std::abs(x - bound) <= 1e-9 * std::max(1.0, std::abs(bound)); }

std::vector<double> Strided(const std::vector<double>& v, std::size_t stride) {
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); i += stride) out.push_back(v[i]);
  if (!v.empty() && (v.size() - 1) % stride != 0) out.push_back(v.back());
  return out;
}

/// The first push's start in an episode (0 without a push).
double FirstPushTime(const EpisodeDigest& e) {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& p : e.pushes) t = std::min(t, p.t_s);
  return std::isfinite(t) ? t : 0.0;
}

}  // namespace

nlohmann::json ScenarioProtocolOf(const StoredCampaign& campaign) {
  nlohmann::json p = ProtocolOf(campaign);
  p.erase("plant");
  p.erase("plant_options");
  for (const auto& reg : BuiltinPlantSections()) {
    if (!reg.options_key.empty()) p.erase(reg.options_key);
    if (!reg.robot_section.empty() && p["robot"].is_object()) p["robot"].erase(reg.robot_section);
  }
  return p;
}

std::vector<GaitEvent> GaitEvents(const Trace& tr, const std::optional<LimitsSpec>& limits) {
  std::vector<GaitEvent> ev;
  if (tr.rows.empty()) return ev;
  const std::size_t it = tr.Column("t"), il = tr.Column("lambda"), ily = tr.Column("L_y"),
                    ilx = tr.Column("L_x"), iyo = tr.Column("y_offset"), ixo = tr.Column("x_offset"),
                    isc = tr.Column("step_count"), ifx = tr.Column("foot_x_W"), ify = tr.Column("foot_y_W");
  const bool checks = limits.has_value();
  const LimitsSpec l = limits.value_or(LimitsSpec{});
  std::int64_t step = 0;
  std::set<std::string> clamped;  // clamps already hit in the current controller step
  for (std::size_t k = 0; k < tr.rows.size(); ++k) {
    const auto& r = tr.rows[k];
    if (k > 0 && r[il] != tr.rows[k - 1][il]) {
      ++step;
      clamped.clear();
      ev.push_back({"step", step, r[it], 0.0, 0.0, ""});
    }
    if (k > 0 && r[isc] != tr.rows[k - 1][isc])
      ev.push_back({"foothold", static_cast<std::int64_t>(r[isc]), r[it], r[ifx], r[ify], ""});
    const double lambda = r[il];
    auto clamp = [&](bool hit, const char* what) {
      if (hit && clamped.insert(what).second) ev.push_back({"clamp", step, r[it], 0.0, 0.0, what});
    };
    if (!checks) continue;
    const double w = lambda * r[ily];
    clamp(AtBound(w, l.step_width_m.lo), "step width at its minimum");
    clamp(AtBound(w, l.step_width_m.hi), "step width at its maximum");
    clamp(AtBound(std::abs(r[ilx]), l.step_length_max_m), "step length at its maximum");
    const double z = lambda * r[iyo];
    clamp(AtBound(z, l.zmp_y_m.lo) || AtBound(z, l.zmp_y_m.hi), "lateral ZMP offset at its limit");
    clamp(AtBound(r[ixo], l.zmp_x_m.lo) || AtBound(r[ixo], l.zmp_x_m.hi), "sagittal ZMP offset at its limit");
  }
  return ev;
}

TriageResult TriagePair(const Trace& a, const Trace& b, const EpisodeDigest& da, const EpisodeDigest& db,
                        const std::optional<LimitsSpec>& limits_a, const std::optional<LimitsSpec>& limits_b, double from_a,
                        double from_b, const DiffThresholds& th) {
  TriageResult r;
  r.index = da.index;
  r.from_s = from_a;
  r.from_b_s = from_b;
  r.fell_a = da.fell || da.status != EpisodeStatus::kOk;
  r.fell_b = db.fell || db.status != EpisodeStatus::kOk;
  r.t_fall_a = da.t_fall_s;
  r.t_fall_b = db.t_fall_s;
  r.reason_a = da.fell ? da.fall_reason : (da.status != EpisodeStatus::kOk ? StatusName(da.status) : "");
  r.reason_b = db.fell ? db.fall_reason : (db.status != EpisodeStatus::kOk ? StatusName(db.status) : "");

  // Capture points, each side aligned at its own first push (the same gait event, which the two
  // plants reach at different times) and taken relative to where it was then: how differently
  // the two capture points respond to the same push.
  {
    const std::size_t ta = a.Column("t"), xa = a.Column("cp_x_W"), ya = a.Column("cp_y_W");
    const std::size_t tb = b.Column("t"), xb = b.Column("cp_x_W"), yb = b.Column("cp_y_W");
    std::size_t ka = 0, kb = 0;
    while (ka < a.rows.size() && a.rows[ka][ta] + 1e-12 < from_a) ++ka;
    while (kb < b.rows.size() && b.rows[kb][tb] + 1e-12 < from_b) ++kb;
    if (ka < a.rows.size() && kb < b.rows.size()) {
      const double ax0 = a.rows[ka][xa], ay0 = a.rows[ka][ya], bx0 = b.rows[kb][xb], by0 = b.rows[kb][yb];
      for (std::size_t ia = ka, ib = kb; ia < a.rows.size() && ib < b.rows.size(); ++ia, ++ib) {
        const double d = std::hypot((a.rows[ia][xa] - ax0) - (b.rows[ib][xb] - bx0),
                                    (a.rows[ia][ya] - ay0) - (b.rows[ib][yb] - by0));
        if (!std::isfinite(d)) continue;
        r.cp_max_distance_m = std::max(r.cp_max_distance_m, d);
        if (!r.cp_divergence_s && d > th.cp_threshold_m) r.cp_divergence_s = a.rows[ia][ta];
      }
    }
  }

  // Gait events from the first push on, compared in time order.
  // Steps are numbered from the first push on (the exchange at which it fires is step 1 when a
  // gait-cycle trigger fired it): the two plants' step counts need not agree before it (the
  // GTX-III's steps are shorter than the nominal ones).
  auto after = [&](std::vector<GaitEvent> v, double from_s) {
    // Footholds relative to the support ankle at the push (the plants have walked different
    // distances by then).
    std::int64_t steps_before = 0;
    double x0 = 0.0, y0 = 0.0;
    for (const auto& e : v)
      if (e.t_s + 1e-12 < from_s) {
        if (e.kind == "step") steps_before = std::max(steps_before, e.step);
        if (e.kind == "foothold") { x0 = e.x; y0 = e.y; }
      }
    v.erase(std::remove_if(v.begin(), v.end(), [&](const GaitEvent& e) { return e.t_s + 1e-12 < from_s; }), v.end());
    std::int64_t footholds = 0;
    for (auto& e : v) {
      if (e.kind == "foothold") {
        e.step = ++footholds;
        e.x -= x0;
        e.y -= y0;
      }
      else e.step -= steps_before;
    }
    return v;
  };
  const auto ea = after(GaitEvents(a, limits_a), from_a), eb = after(GaitEvents(b, limits_b), from_b);
  struct Candidate {
    double t;
    std::string kind, detail;
  };
  std::vector<Candidate> found;
  auto of_kind = [](const std::vector<GaitEvent>& v, const std::string& kind) {
    std::map<std::int64_t, const GaitEvent*> m;
    for (const auto& e : v)
      if (e.kind == kind && !m.count(e.step)) m[e.step] = &e;
    return m;
  };
  // Steps and footholds matched by number; a step that one side reached and the other did not
  // (it fell first) is the fall's difference, found below.
  const auto sa = of_kind(ea, "step"), sb = of_kind(eb, "step");
  for (const auto& [k, e] : sa) {
    const auto it = sb.find(k);
    if (it == sb.end()) continue;
    const double da_s = e->t_s - from_a, db_s = it->second->t_s - from_b;
    if (std::abs(da_s - db_s) > th.step_time_tol_s) {
      found.push_back({std::min(da_s, db_s), "step time",
                       "controller step " + std::to_string(k) + " after the first push, " + FormatF(da_s, 3) +
                           " s after it (A, at " + FormatF(e->t_s, 3) + " s) and " + FormatF(db_s, 3) + " s (B, at " +
                           FormatF(it->second->t_s, 3) + " s)"});
      break;
    }
  }
  const auto fa = of_kind(ea, "foothold"), fb = of_kind(eb, "foothold");
  for (const auto& [k, e] : fa) {
    const auto it = fb.find(k);
    if (it == fb.end()) continue;
    const double d = std::hypot(e->x - it->second->x, e->y - it->second->y);
    if (d > th.foothold_tol_m) {
      found.push_back({std::max(e->t_s - from_a, it->second->t_s - from_b), "foothold",
                       "foothold " + std::to_string(k) + " after the first push " + FormatF(1000.0 * d, 0) +
                           " mm apart, relative to the support ankle at the push (A (" + FormatF(e->x, 3) + ", " +
                           FormatF(e->y, 3) + ") m, B (" + FormatF(it->second->x, 3) + ", " +
                           FormatF(it->second->y, 3) + ") m)"});
      break;
    }
  }
  // A clamp hit in a controller step on one side only.
  {
    std::map<std::pair<std::int64_t, std::string>, double> ca, cb;
    for (const auto& e : ea)
      if (e.kind == "clamp") ca.emplace(std::make_pair(e.step, e.what), e.t_s);
    for (const auto& e : eb)
      if (e.kind == "clamp") cb.emplace(std::make_pair(e.step, e.what), e.t_s);
    const std::int64_t last_a = sa.empty() ? 0 : sa.rbegin()->first, last_b = sb.empty() ? 0 : sb.rbegin()->first;
    std::optional<Candidate> best;
    auto scan = [&](const auto& mine, const auto& theirs, std::int64_t their_last, const char* who, double from) {
      for (const auto& [key, t_abs] : mine) {
        if (key.first > their_last) continue;  // the other side never reached that step
        if (theirs.count(key)) continue;
        const double t = t_abs - from;
        if (!best || t < best->t)
          best = Candidate{t, "clamp hit",
                           std::string(who) + " only: " + key.second + " in controller step " +
                               std::to_string(key.first) + " at " + FormatF(t_abs, 3) + " s"};
      }
    };
    scan(ca, cb, last_b, "A", from_a);
    scan(cb, ca, last_a, "B", from_b);
    if (best) found.push_back(*best);
  }
  // The outcome: one side fell, or both fell for different reasons.
  if (r.fell_a != r.fell_b || (r.fell_a && r.fell_b && r.reason_a != r.reason_b)) {
    const double t = std::min(r.fell_a && r.t_fall_a ? *r.t_fall_a - from_a : 1e300, r.fell_b && r.t_fall_b ? *r.t_fall_b - from_b : 1e300);
    std::string detail = "A " + (r.fell_a ? "fell (" + r.reason_a + ")" + (r.t_fall_a ? " at " + FormatF(*r.t_fall_a, 3) + " s" : "") : std::string("walked on")) +
                         ", B " + (r.fell_b ? "fell (" + r.reason_b + ")" + (r.t_fall_b ? " at " + FormatF(*r.t_fall_b, 3) + " s" : "") : std::string("walked on"));
    found.push_back({t < 1e299 ? t : 0.0, "fall", detail});
  }
  if (found.empty()) {
    r.first_kind = "none";
    r.first_detail = "no gait event differs beyond the thresholds (the requirement's margin does)";
    return r;
  }
  const auto first = std::min_element(found.begin(), found.end(), [](const Candidate& x, const Candidate& y) { return x.t < y.t; });
  r.first_kind = first->kind;
  r.first_t_s = from_a + first->t;  // on A's clock: the time after the push, from A's push
  r.first_detail = first->detail;
  return r;
}

Diff MakeDiff(CampaignAnalysis a, CampaignAnalysis b) {
  Diff d;
  d.plant_a = PlantOf(a);
  d.plant_b = PlantOf(b);
  const nlohmann::json pa = ScenarioProtocolOf(a.campaign), pb = ScenarioProtocolOf(b.campaign);
  if (pa != pb) {
    std::ostringstream os;
    os << "cannot diff " << b.db_path << " with " << a.db_path
       << ": the databases do not run the same scenarios (gait, duration_s, faults, seed, the physical "
          "robot and the requirements must agree; the plant, its options, the controller and "
          "robot.limits may differ). Differences (A vs B): ";
    const auto diffs = DiffJson(pa, pb, 20);
    for (std::size_t i = 0; i < diffs.size(); ++i) os << (i ? "; " : "") << diffs[i];
    throw InputError(os.str());
  }
  for (const auto& line : DiffJson(ProtocolOf(a.campaign), ProtocolOf(b.campaign), 10))
    d.differences.push_back(line);
  for (const auto& line : DiffJson(a.campaign.controller, b.campaign.controller, 10))
    d.differences.push_back("controller " + line);
  for (const auto& line : DiffJson(LimitsOf(a), LimitsOf(b), 10)) d.differences.push_back("robot.limits " + line);
  if (a.requirements.size() != b.requirements.size())
    throw InputError("cannot diff " + b.db_path + " with " + a.db_path + ": they judge different requirements");
  for (std::size_t j = 0; j < a.requirements.size(); ++j)
    if (a.requirements[j].target.id != b.requirements[j].target.id)
      throw InputError("cannot diff " + b.db_path + " with " + a.db_path + ": requirement " +
                       std::to_string(j) + " is " + a.requirements[j].target.id + " in A and " +
                       b.requirements[j].target.id + " in B");

  std::size_t ib = 0;
  for (const auto& e : a.episodes) {
    while (ib < b.episodes.size() && b.episodes[ib].index < e.index) ++ib;
    if (ib < b.episodes.size() && b.episodes[ib].index == e.index) d.paired.push_back(e.index);
  }
  if (d.paired.empty())
    throw InputError("cannot diff " + b.db_path + " with " + a.db_path + ": no episode index is in both");

  auto tally = [&](AgreementRow& row, auto fails) {
    for (std::int64_t i : d.paired) {
      const bool fa = fails(*a.Find(i), true), fb = fails(*b.Find(i), false);
      if (fa && fb) ++row.both_fail;
      else if (!fa && !fb) ++row.both_pass;
      else if (fa) { ++row.only_a_fails; row.only_a.push_back(i); }
      else { ++row.only_b_fails; row.only_b.push_back(i); }
    }
    row.mcnemar = stats::McNemarExact(row.only_b_fails, row.only_a_fails);
    row.p_only_a_more = stats::McNemarExact(row.only_a_fails, row.only_b_fails).p_greater;
  };
  for (std::size_t j = 0; j < a.requirements.size(); ++j) {
    AgreementRow row;
    row.id = a.requirements[j].target.id;
    tally(row, [j](const EpisodeDigest& e, bool) { return e.outcomes[j].failed; });
    d.rows.push_back(std::move(row));
  }
  d.survival.id = "fell (or status not ok)";
  tally(d.survival, [](const EpisodeDigest& e, bool) { return !e.survived; });
  std::set<std::int64_t> dis;
  for (const auto& row : d.rows) {
    dis.insert(row.only_a.begin(), row.only_a.end());
    dis.insert(row.only_b.begin(), row.only_b.end());
  }
  d.disagreeing = static_cast<std::int64_t>(dis.size());
  d.a = std::move(a);
  d.b = std::move(b);
  return d;
}

nlohmann::json DiffToJson(const Diff& d) {
  auto side = [](const CampaignAnalysis& a, const std::string& plant) {
    return nlohmann::json{{"database", a.db_path},       {"campaign", a.manifest.campaign_name},
                          {"plant", plant},              {"config_hash", a.manifest.config_hash},
                          {"code_version", a.manifest.code_version}, {"episodes", a.n},
                          {"survived", a.survived}};
  };
  auto row_json = [](const AgreementRow& r) {
    return nlohmann::json{{"id", r.id},
                          {"both_pass", r.both_pass},
                          {"both_fail", r.both_fail},
                          {"only_a_fails", r.only_a_fails},
                          {"only_b_fails", r.only_b_fails},
                          {"mcnemar_p_two_sided", r.mcnemar.p_two_sided},
                          {"mcnemar_p_only_b_more", r.mcnemar.p_greater},
                          {"mcnemar_p_only_a_more", r.p_only_a_more},
                          {"only_a", r.only_a},
                          {"only_b", r.only_b}};
  };
  nlohmann::json j = {{"format", "gaitproof-diff-1"},
                      {"a", side(d.a, d.plant_a)},
                      {"b", side(d.b, d.plant_b)},
                      {"scenario_protocol_hash", ProtocolHash(ScenarioProtocolOf(d.a.campaign))},
                      {"differences", d.differences},
                      {"paired_episodes", d.paired.size()},
                      {"thresholds",
                       {{"cp_threshold_m", d.thresholds.cp_threshold_m},
                        {"step_time_tol_s", d.thresholds.step_time_tol_s},
                        {"foothold_tol_m", d.thresholds.foothold_tol_m}}},
                      {"survival", row_json(d.survival)}};
  j["requirements"] = nlohmann::json::array();
  for (const auto& r : d.rows) j["requirements"].push_back(row_json(r));
  std::map<std::string, std::vector<std::int64_t>> groups;
  nlohmann::json eps = nlohmann::json::array();
  for (const auto& t : d.triage) {
    groups[t.error.empty() ? t.first_kind : "replay failed"].push_back(t.index);
    auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
    eps.push_back({{"index", t.index},
                   {"disagreeing", t.disagreeing},
                   {"from_s", t.from_s},
                   {"from_b_s", t.from_b_s},
                   {"cp_divergence_s", opt(t.cp_divergence_s)},
                   {"cp_max_distance_m", t.cp_max_distance_m},
                   {"first_event", {{"kind", t.first_kind}, {"t_s", opt(t.first_t_s)}, {"detail", t.first_detail}}},
                   {"a", {{"fell", t.fell_a}, {"t_fall_s", opt(t.t_fall_a)}, {"reason", t.reason_a},
                          {"replay", ReplayCommand(d.a.db_path, t.index)}}},
                   {"b", {{"fell", t.fell_b}, {"t_fall_s", opt(t.t_fall_b)}, {"reason", t.reason_b},
                          {"replay", ReplayCommand(d.b.db_path, t.index)}}},
                   {"error", t.error}});
  }
  nlohmann::json g = nlohmann::json::array();
  for (const auto& [kind, idx] : groups) g.push_back({{"first_event", kind}, {"count", idx.size()}, {"episodes", idx}});
  j["triage"] = {{"disagreeing_episodes", d.disagreeing},
                 {"limit", d.triage_limit},
                 {"triaged", d.triage.size()},
                 {"groups", g},
                 {"episodes", eps}};
  return j;
}

namespace {

constexpr const char* kCss = R"CSS(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 24px auto;
       max-width: 1000px; color: #222; background: #fff; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 32px; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
.fail { color: #b00020; font-weight: bold; } .pass { color: #1b7f3b; font-weight: bold; }
figure { margin: 12px 0 20px 0; } figcaption { font-size: 12px; color: #555; max-width: 900px; }
code { background: #f5f5f5; padding: 1px 4px; font-size: 12px; overflow-wrap: anywhere; }
.note { color: #666; font-size: 13px; }
)CSS";

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

/// Ground plane and lateral against time, both episodes on one figure each.
std::string OverlayFigures(const Diff& d, const TriageResult& t, const Trace& a, const Trace& b) {
  std::string out;
  auto series = [](const Trace& tr, const char* col) {
    const auto v = tr.Values(col);
    const std::size_t stride = std::max<std::size_t>(1, (v.size() + kMaxTracePoints - 1) / kMaxTracePoints);
    return Strided(v, stride);
  };
  const auto ta = series(a, "t"), tb = series(b, "t");
  const auto cxa = series(a, "cp_x_W"), cya = series(a, "cp_y_W"), cxb = series(b, "cp_x_W"), cyb = series(b, "cp_y_W");
  const auto mxa = series(a, "com_x_W"), mya = series(a, "com_y_W"), mxb = series(b, "com_x_W"), myb = series(b, "com_y_W");
  const auto fxa = a.Values("foot_x_W"), fya = a.Values("foot_y_W"), fxb = b.Values("foot_x_W"), fyb = b.Values("foot_y_W");
  auto footholds = [](const std::vector<double>& x, const std::vector<double>& y, std::vector<double>* ox, std::vector<double>* oy) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (i == 0 || x[i] != x[i - 1] || y[i] != y[i - 1]) {
        ox->push_back(x[i]);
        oy->push_back(y[i]);
      }
  };
  std::vector<double> hxa, hya, hxb, hyb;
  footholds(fxa, fya, &hxa, &hya);
  footholds(fxb, fyb, &hxb, &hyb);
  std::vector<double> all_x, all_y;
  for (const std::vector<double>* v : {&cxa, &cxb, &mxa, &mxb, static_cast<const std::vector<double>*>(&hxa), static_cast<const std::vector<double>*>(&hxb)}) all_x.insert(all_x.end(), v->begin(), v->end());
  for (const std::vector<double>* v : {&cya, &cyb, &mya, &myb, static_cast<const std::vector<double>*>(&hya), static_cast<const std::vector<double>*>(&hyb)}) all_y.insert(all_y.end(), v->begin(), v->end());
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  ExpandToFit(all_x, &x0, &x1);
  ExpandToFit(all_y, &y0, &y1);
  const std::string la = "A " + d.plant_a, lb = "B " + d.plant_b;
  SvgPlot g("Episode " + std::to_string(t.index) + " on both sides, ground plane",
            {x0, x1, "x in the world frame {W} (m)"}, {y0, y1, "y in the world frame {W} (m)"}, 900, 400);
  g.EqualAspect();
  g.Line(mxa, mya, kAColor, la + " COM", 1.6);
  g.Line(cxa, cya, kAColor, la + " capture point", 1.2, "5 3");
  g.Points(hxa, hya, kAColor, la + " footholds", 2.5);
  g.Line(mxb, myb, kBColor, lb + " COM", 1.6);
  g.Line(cxb, cyb, kBColor, lb + " capture point", 1.2, "5 3");
  g.Points(hxb, hyb, kBColor, lb + " footholds", 2.5);
  out += Figure(g.Render(), "COM (solid), capture point (dashed) and footholds (support ankle after each exchange) "
                            "of both episodes in the world frame, equal scales.");

  double t_end = std::max(ta.empty() ? 0.0 : ta.back(), tb.empty() ? 0.0 : tb.back());
  std::vector<double> vals = cya;
  for (const std::vector<double>* v : {&cyb, &mya, &myb}) vals.insert(vals.end(), v->begin(), v->end());
  double v0 = 0, v1 = 0;
  ExpandToFit(vals, &v0, &v1);
  SvgPlot p("Episode " + std::to_string(t.index) + ", lateral (y) against time", {0.0, std::max(t_end, 1e-3), "time t (s)"},
            {v0, v1, "y in the world frame {W} (m)"}, 900, 320);
  const auto push = a.Values("push_x_N"), pushy = a.Values("push_y_N"), tt = a.Values("t");
  for (std::size_t k = 0; k < tt.size(); ++k) {
    const bool on = push[k] != 0.0 || pushy[k] != 0.0;
    if (on && (k == 0 || (push[k - 1] == 0.0 && pushy[k - 1] == 0.0))) {
      std::size_t e = k;
      while (e + 1 < tt.size() && (push[e + 1] != 0.0 || pushy[e + 1] != 0.0)) ++e;
      p.Rect(tt[k], v0, tt[e] + (tt.size() > 1 ? tt[1] - tt[0] : 0.0), v1, kPushColor, "none", "push", 0.18);
    }
  }
  p.Legend("push active", kPushColor, "band");
  p.Line(ta, mya, kAColor, la + " COM", 1.6);
  p.Line(ta, cya, kAColor, la + " capture point", 1.2, "5 3");
  p.Line(tb, myb, kBColor, lb + " COM", 1.6);
  p.Line(tb, cyb, kBColor, lb + " capture point", 1.2, "5 3");
  if (t.cp_divergence_s) p.VLine(*t.cp_divergence_s, "#ff7f0e", "capture points apart", "2 2");
  if (t.first_t_s) p.VLine(*t.first_t_s, kEventColor, "first differing event", "");
  if (t.fell_a && t.t_fall_a) p.VLine(*t.t_fall_a, kAColor, "A fall", "6 2");
  if (t.fell_b && t.t_fall_b) p.VLine(*t.t_fall_b, kBColor, "B fall", "6 2");
  out += Figure(p.Render(), "Lateral COM and capture point of both episodes; shaded: pushes; orange: the capture points "
                            "first more than " + FormatG(d.thresholds.cp_threshold_m, 3) +
                                " m apart; green: the first differing gait event.");
  return out;
}

/// Pushes that felled one side only, by direction and impulse of the push the fall is
/// attributed to (every push of a gait-cycle trigger starts at the same gait event).
std::string OnlyOneFellFigure(const Diff& d) {
  std::vector<double> xa, ya, xb, yb;
  auto add = [](const CampaignAnalysis& a, const std::vector<std::int64_t>& idx, std::vector<double>* x, std::vector<double>* y) {
    for (std::int64_t i : idx) {
      const EpisodeDigest* e = a.Find(i);
      if (!e || !e->fall_push) continue;
      x->push_back(e->pushes[*e->fall_push].direction_deg);
      y->push_back(e->pushes[*e->fall_push].impulse_Ns);
    }
  };
  add(d.a, d.survival.only_a, &xa, &ya);
  add(d.b, d.survival.only_b, &xb, &yb);
  double y1 = 0.0;
  for (double v : ya) y1 = std::max(y1, v);
  for (double v : yb) y1 = std::max(y1, v);
  if (!(y1 > 0.0)) y1 = 1.0;
  SvgPlot p("Pushes that felled one side only", {0.0, 360.0, "push direction atan2(F_y, F_x) (deg; 0 = forward, 90 = left)"},
            {0.0, y1 * 1.05, "push impulse |J| = |F|·Δt (N·s)"}, 900, 380);
  p.Crosses(xa, ya, kAColor, "only A (" + d.plant_a + ") fell: " + std::to_string(xa.size()));
  p.Crosses(xb, yb, kBColor, "only B (" + d.plant_b + ") fell: " + std::to_string(xb.size()));
  for (double v : {90.0, 180.0, 270.0}) p.VLine(v, "#bbbbbb", "", "2 3");
  std::string cap = "Each cross is an episode that fell on one side only, at the direction and impulse of the push its "
                    "fall is attributed to (the last push before the fall).";
  // Where each side fell alone, by quadrant of the push direction.
  auto quadrants = [](const std::vector<double>& x) {
    std::int64_t q[4] = {0, 0, 0, 0};
    for (double v : x) ++q[static_cast<int>(std::fmod(v + 45.0, 360.0) / 90.0) % 4];
    return "forward " + std::to_string(q[0]) + ", left " + std::to_string(q[1]) + ", backward " + std::to_string(q[2]) +
           ", right " + std::to_string(q[3]);
  };
  cap += " Only A fell, by push direction (±45°): " + quadrants(xa) + "; only B: " + quadrants(xb) + ".";
  return Figure(p.Render(), cap);
}

}  // namespace

std::string DiffHtml(const Diff& d, const std::vector<DiffFigureTraces>& traces, ReplayLinks* links,
                     const std::string& page_dir) {
  std::ostringstream h;
  const std::string title = "gaitproof diff: " + d.a.manifest.campaign_name + " (" + d.plant_a + ") vs " +
                            d.b.manifest.campaign_name + " (" + d.plant_b + ")";
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << Esc(title)
    << "</title>\n<style>" << kCss << "</style></head><body>\n<h1>" << Esc(title) << "</h1>\n";
  h << "<table><tr><th></th><th>A</th><th>B</th></tr>\n";
  auto row2 = [&](const std::string& k, const std::string& a, const std::string& b) {
    h << "<tr><th>" << Esc(k) << "</th><td>" << a << "</td><td>" << b << "</td></tr>\n";
  };
  row2("database", "<code>" + Esc(d.a.db_path) + "</code>", "<code>" + Esc(d.b.db_path) + "</code>");
  row2("campaign", Esc(d.a.manifest.campaign_name), Esc(d.b.manifest.campaign_name));
  row2("plant", Esc(d.plant_a), Esc(d.plant_b));
  row2("config hash", "<code>" + Esc(d.a.manifest.config_hash) + "</code>", "<code>" + Esc(d.b.manifest.config_hash) + "</code>");
  row2("code version", Esc(d.a.manifest.code_version), Esc(d.b.manifest.code_version));
  row2("episodes", std::to_string(d.a.n), std::to_string(d.b.n));
  row2("survived", std::to_string(d.a.survived), std::to_string(d.b.survived));
  h << "</table>\n<p>Same scenarios (<code>" << Esc(ProtocolHash(ScenarioProtocolOf(d.a.campaign)))
    << "</code>): " << d.paired.size() << " paired episodes (same seed and index, the same pushes at the same "
       "controller gait events). Allowed differences:</p>\n<ul>\n";
  for (const auto& line : d.differences) h << "<li><code>" << Esc(line) << "</code></li>\n";
  if (d.differences.empty()) h << "<li>none</li>\n";
  h << "</ul>\n";

  h << "<h2>Agreement per requirement</h2>\n<p>McNemar's exact test on the discordant pairs (under "
       "agreement, only-A and only-B failures are equally likely); one-sided p for each side failing alone more often.</p>\n";
  h << "<table><tr><th>requirement</th><th>both pass</th><th>both fail</th><th>only A fails</th><th>only B fails</th>"
       "<th>McNemar p (two-sided)</th><th>p (A fails alone more)</th><th>p (B fails alone more)</th></tr>\n";
  for (const AgreementRow* r : [&] {
         std::vector<const AgreementRow*> v;
         for (const auto& x : d.rows) v.push_back(&x);
         v.push_back(&d.survival);
         return v;
       }()) {
    h << "<tr><td>" << Esc(r->id) << "</td><td>" << r->both_pass << "</td><td>" << r->both_fail << "</td><td>"
      << r->only_a_fails << "</td><td>" << r->only_b_fails << "</td><td>" << FormatProbability(r->mcnemar.p_two_sided)
      << "</td><td>" << FormatProbability(r->p_only_a_more) << "</td><td>" << FormatProbability(r->mcnemar.p_greater)
      << "</td></tr>\n";
  }
  h << "</table>\n";
  h << "<h2>Which pushes fell which side</h2>\n" << OnlyOneFellFigure(d);

  h << "<h2>Triage of the disagreeing episodes</h2>\n<p>" << d.disagreeing
    << " episodes fail a requirement on one side only; " << d.triage.size() << " triaged"
    << (static_cast<std::int64_t>(d.triage.size()) < d.disagreeing ? " (those disagreeing on a fall first, then by index, up to the limit of " + std::to_string(d.triage_limit) + ")" : "")
    << ". Each pair was replayed and each side measured from its own first push (the same gait event, reached at different "
       "times): capture points, relative to where each was at the push, more than "
    << FormatG(d.thresholds.cp_threshold_m, 3) << " m apart; a controller step more than "
    << FormatG(d.thresholds.step_time_tol_s, 3) << " s apart in time after the push; a foothold (relative to the support ankle at the push) more than "
    << FormatG(d.thresholds.foothold_tol_m, 3) << " m apart; a clamp hit on one side only; the fall. "
       "Neither plant reports contact slip or torque saturation in its trace, so neither is compared.</p>\n";
  std::map<std::string, std::vector<const TriageResult*>> groups;
  for (const auto& t : d.triage) groups[t.error.empty() ? t.first_kind : "replay failed"].push_back(&t);
  h << "<table><tr><th>first differing event</th><th>episodes</th><th>only A fell / only B fell / both / neither</th>"
       "<th>median time from the first push to the event (s)</th><th>median capture-point divergence after the first push (s)</th>"
       "<th>first episodes</th></tr>\n";
  for (const auto& [kind, v] : groups) {
    std::int64_t oa = 0, ob = 0, both = 0, none = 0;
    std::vector<double> dt, dc;
    for (const auto* t : v) {
      if (t->fell_a && !t->fell_b) ++oa; else if (t->fell_b && !t->fell_a) ++ob; else if (t->fell_a) ++both; else ++none;
      if (t->first_t_s) dt.push_back(*t->first_t_s - t->from_s);
      if (t->cp_divergence_s) dc.push_back(*t->cp_divergence_s - t->from_s);
    }
    auto median = [](std::vector<double> x) -> std::string {
      if (x.empty()) return "—";
      std::sort(x.begin(), x.end());
      const std::size_t n = x.size();
      return FormatG(n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]), 3);
    };
    h << "<tr><td>" << Esc(kind) << "</td><td>" << v.size() << "</td><td>" << oa << " / " << ob << " / " << both << " / "
      << none << "</td><td>" << median(dt) << "</td><td>" << median(dc) << "</td><td>";
    for (std::size_t i = 0; i < v.size() && i < 8; ++i) h << (i ? ", " : "") << v[i]->index;
    h << "</td></tr>\n";
  }
  h << "</table>\n";

  std::size_t drawn = 0;
  for (const auto& [kind, v] : groups) {
    if (drawn >= kMaxGroupFigures) break;
    const TriageResult* t = v.front();
    h << "<h3>" << Esc(kind) << ": episode " << t->index << "</h3>\n<p>" << Esc(t->first_detail);
    if (t->cp_divergence_s) h << "; capture points " << FormatG(d.thresholds.cp_threshold_m, 3) << " m apart at " << FormatF(*t->cp_divergence_s, 3) << " s";
    h << ". Disagreeing: " << Esc([&] { std::string s; for (const auto& x : t->disagreeing) s += (s.empty() ? "" : ", ") + x; return s; }())
      << ".</p>\n<ul><li>A: <code>" << Esc(ReplayCommand(d.a.db_path, t->index)) << "</code></li><li>B: <code>"
      << Esc(ReplayCommand(d.b.db_path, t->index)) << "</code></li>"
      << (links ? "<li>" + links->Link(t->index, "both on one page, in 3D") + "</li>" : std::string()) << "</ul>\n";
    for (const auto& ft : traces)
      if (ft.index == t->index) {
        try {
          h << OverlayFigures(d, *t, ft.a, ft.b);
        } catch (const InputError& e) {
          h << "<p class=\"note\">The replayed traces cannot be drawn: " << Esc(e.what()) << "</p>\n";
        }
      }
    ++drawn;
  }

  h << "<h2>Every triaged episode</h2>\n<table><tr><th>episode</th><th>disagreeing</th><th>first differing event</th>"
       "<th>at (s)</th><th>capture points apart at (s)</th><th>A</th><th>B</th></tr>\n";
  for (const auto& t : d.triage) {
    std::string dis;
    for (const auto& x : t.disagreeing) dis += (dis.empty() ? "" : ", ") + x;
    auto side = [](bool fell, const std::optional<double>& tf, const std::string& reason) {
      return fell ? "fell (" + reason + ")" + (tf ? " " + FormatF(*tf, 3) + " s" : "") : std::string("walked on");
    };
    h << "<tr><td>" << t.index << "</td><td>" << Esc(dis) << "</td><td>"
      << Esc(t.error.empty() ? t.first_kind + ": " + t.first_detail : "replay failed: " + t.error) << "</td><td>"
      << (t.first_t_s ? FormatF(*t.first_t_s, 3) : "—") << "</td><td>"
      << (t.cp_divergence_s ? FormatF(*t.cp_divergence_s, 3) : "—") << "</td><td>"
      << Esc(side(t.fell_a, t.t_fall_a, t.reason_a)) << "</td><td>" << Esc(side(t.fell_b, t.t_fall_b, t.reason_b))
      << "</td></tr>\n";
  }
  h << "</table>\n" << (links ? links->NoteHtml(page_dir) : std::string()) << "</body></html>\n";
  return h.str();
}

int RunDiff(const DiffOptions& options, const DiffTraceProvider& provider, std::ostream& out) {
  namespace fs = std::filesystem;
  for (const double* v : {&options.thresholds.cp_threshold_m, &options.thresholds.step_time_tol_s,
                          &options.thresholds.foothold_tol_m})
    if (!(std::isfinite(*v) && *v > 0.0))
      throw InputError("diff: --cp-threshold, --step-time-tol and --foothold-tol must be positive and finite, got " +
                       FormatG(*v, 6));
  if (options.triage_limit < 0) throw InputError("diff: --triage-limit must be at least 0");
  const CompletenessPolicy policy{true, options.allow_incomplete, "diff"};
  CheckCompleteness(options.a_db, policy, out);
  CheckCompleteness(options.b_db, policy, out);
  const CampaignAnalysis a = AnalyzeDatabase(options.a_db), b = AnalyzeDatabase(options.b_db);
  RefuseSweep(a, "diff");
  RefuseSweep(b, "diff");
  Diff d = MakeDiff(a, b);
  d.thresholds = options.thresholds;
  d.triage_limit = options.triage_limit;

  // Episodes to triage: those disagreeing on a fall first, then the others, by index.
  std::map<std::int64_t, std::vector<std::string>> disagree;
  for (const auto& r : d.rows) {
    for (std::int64_t i : r.only_a) disagree[i].push_back(r.id);
    for (std::int64_t i : r.only_b) disagree[i].push_back(r.id);
  }
  const std::set<std::int64_t> fall_dis = [&] {
    std::set<std::int64_t> s(d.survival.only_a.begin(), d.survival.only_a.end());
    s.insert(d.survival.only_b.begin(), d.survival.only_b.end());
    return s;
  }();
  std::vector<std::int64_t> order;
  for (const auto& [i, ids] : disagree)
    if (fall_dis.count(i)) order.push_back(i);
  for (const auto& [i, ids] : disagree)
    if (!fall_dis.count(i)) order.push_back(i);
  if (static_cast<std::int64_t>(order.size()) > options.triage_limit) order.resize(static_cast<std::size_t>(options.triage_limit));
  std::sort(order.begin(), order.end());

  const std::optional<LimitsSpec>& la = d.a.campaign.limits;
  const std::optional<LimitsSpec>& lb = d.b.campaign.limits;
  std::vector<TriageResult> results(order.size());
  std::vector<std::optional<std::pair<Trace, Trace>>> kept(order.size());
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t k = next++; k < order.size(); k = next++) {
      const std::int64_t i = order[k];
      const EpisodeDigest& ea = *d.a.Find(i);
      const EpisodeDigest& eb = *d.b.Find(i);
      TriageResult& r = results[k];
      try {
        if (!provider) throw RuntimeFailure("no replay is available to diff");
        Trace ta = provider(options.a_db, i);
        Trace tb = provider(options.b_db, i);
        r = TriagePair(ta, tb, ea, eb, la, lb, FirstPushTime(ea), FirstPushTime(eb), d.thresholds);
        kept[k] = std::make_pair(std::move(ta), std::move(tb));
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        r = TriageResult{};
        r.index = i;
        r.error = e.what();
      }
      r.disagreeing = disagree.at(i);
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned n_threads = std::min<unsigned>(options.threads > 0 ? static_cast<unsigned>(options.threads) : hw,
                                                static_cast<unsigned>(std::max<std::size_t>(1, order.size())));
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < n_threads; ++w) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  d.triage = std::move(results);

  // Traces for the figures: the first episode of each group.
  std::vector<DiffFigureTraces> figure_traces;
  std::set<std::string> seen;
  for (std::size_t k = 0; k < d.triage.size(); ++k) {
    const auto& t = d.triage[k];
    const std::string g = t.error.empty() ? t.first_kind : "replay failed";
    if (!kept[k] || !seen.insert(g).second) continue;
    figure_traces.push_back({t.index, std::move(kept[k]->first), std::move(kept[k]->second)});
  }

  const std::string json = DiffToJson(d).dump(2) + "\n";
  const std::string dir = options.out_dir.empty() ? "." : options.out_dir;
  ReplayLinks links(d.a.db_path, d.b.db_path);
  std::string html = DiffHtml(d, figure_traces, ReplayPagesAvailable() ? &links : nullptr, dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(dir + ": cannot create the output folder: " + ec.message());
  WriteFileAtomically((fs::path(dir) / "diff.json").string(), json);
  WriteFileAtomically((fs::path(dir) / "diff.html").string(), html);

  out << "gaitproof diff: A " << d.a.db_path << " (" << d.plant_a << "), B " << d.b.db_path << " (" << d.plant_b
      << "): " << d.paired.size() << " paired episodes\n\n";
  out << "| requirement | both pass | both fail | only A fails | only B fails | McNemar p two-sided |\n|---|---|---|---|---|---|\n";
  auto line = [&](const AgreementRow& r) {
    out << "| " << r.id << " | " << r.both_pass << " | " << r.both_fail << " | " << r.only_a_fails << " | "
        << r.only_b_fails << " | " << FormatProbability(r.mcnemar.p_two_sided) << " |\n";
  };
  for (const auto& r : d.rows) line(r);
  line(d.survival);
  std::map<std::string, std::int64_t> counts;
  for (const auto& t : d.triage) ++counts[t.error.empty() ? t.first_kind : "replay failed"];
  out << "\ntriage of " << d.triage.size() << " of " << d.disagreeing << " disagreeing episodes, by first differing event:";
  for (const auto& [k, n] : counts) out << " " << k << " " << n << ";";
  out << "\nwrote " << (fs::path(dir) / "diff.json").string() << " and " << (fs::path(dir) / "diff.html").string() << "\n";
  if (!links.empty()) out << "replay pages (linked from diff.html): " << links.Command(dir) << "\n";
  return 0;
}

}  // namespace gaitproof
