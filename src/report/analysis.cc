#include "report/analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/config.h"
#include "core/error.h"
#include "core/plant_registry.h"

namespace gaitproof {

namespace {

// The fall monitor's reason holds every criterion margin and parameter; the digest keeps only
// the reason itself ("tilt", "height", ...), so that the analysis of a large campaign stays
// small in memory.
std::string ShortFallReason(const std::string& full) {
  const std::string key = "reason=";
  const std::size_t at = full.find(key);
  if (at == std::string::npos) return full.substr(0, 64);
  const std::size_t start = at + key.size();
  const std::size_t end = full.find_first_of(" ;", start);
  return full.substr(start, end == std::string::npos ? std::string::npos : end - start);
}


constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

AppliedPush DigestPush(const PushRecord& p) {
  AppliedPush r;
  r.t_s = p.t_s;
  r.duration_s = p.duration_s;
  r.force_N = p.force_N;
  r.impulse_Ns = p.impulse_Ns;
  double deg = std::atan2(r.force_N[1], r.force_N[0]) * 180.0 / kPi;
  if (deg < 0.0) deg += 360.0;
  if (deg >= 360.0) deg -= 360.0;
  r.direction_deg = deg;
  r.phase = p.phase;
  r.support = p.support;
  return r;
}

/// An episode as read, before the requirement list is settled.
struct RawEpisode {
  EpisodeDigest digest;
  std::vector<Verdict> verdicts;
};

}  // namespace

RequirementTargets TargetsFromJson(const nlohmann::json& set, const std::string& origin) {
  StoredRequirementSet decoded = DecodeRequirementSet(set, origin);
  RequirementTargets t;
  t.origin = origin;
  t.confidence = decoded.confidence;
  t.requirements = std::move(decoded.requirements);
  return t;
}

RequirementTargets TargetsFromSet(const RequirementSet& set, const std::string& origin) {
  return TargetsFromJson(ToJson(set), origin);
}

const EpisodeDigest* CampaignAnalysis::Find(std::int64_t index) const {
  const auto it = std::lower_bound(
      episodes.begin(), episodes.end(), index,
      [](const EpisodeDigest& e, std::int64_t i) { return e.index < i; });
  if (it == episodes.end() || it->index != index) return nullptr;
  return &*it;
}

namespace {

/// The requirements the episodes' verdicts name, in order of first appearance, with the monitor
/// and unit of each.
struct SeenRequirements {
  std::vector<std::string> ids;
  std::map<std::string, std::pair<std::string, std::string>> meta;  // id -> (monitor, unit)
};

EpisodeDigest DigestEpisode(const EpisodeResult& r) {
  EpisodeDigest d;
  d.index = r.index;
  d.status = r.status;
  d.fell = r.fell;
  d.survived = !r.fell && r.status == EpisodeStatus::kOk;
  d.t_fall_s = r.t_fall_s;
  d.fall_reason = ShortFallReason(r.fall_reason);
  d.sim_time_s = r.sim_time_s;
  for (const PushRecord& p : r.params.pushes) d.pushes.push_back(DigestPush(p));
  if (r.fell && r.t_fall_s) {
    for (std::size_t i = 0; i < d.pushes.size(); ++i)
      if (d.pushes[i].t_s < *r.t_fall_s &&
          (!d.fall_push || d.pushes[i].t_s >= d.pushes[*d.fall_push].t_s))
        d.fall_push = i;
  }
  return d;
}

/// Every stored episode as a digest with its verdicts' numbers.
std::vector<RawEpisode> ReadEpisodes(const ResultStore& store, SeenRequirements& seen) {
  std::vector<RawEpisode> raw;
  store.ForEach([&](const EpisodeResult& r) {
    RawEpisode e;
    e.digest = DigestEpisode(r);
    for (const auto& v : r.verdicts) {
      if (seen.meta.emplace(v.requirement_id, std::make_pair(v.monitor, v.unit)).second)
        seen.ids.push_back(v.requirement_id);
    }
    e.verdicts = r.verdicts;
    // Only the numbers and the id are read below; the reason texts (a few hundred bytes each)
    // would make the analysis of a 100,000-episode campaign several hundred MB.
    for (auto& v : e.verdicts) {
      std::string().swap(v.reason);
      std::string().swap(v.monitor);
    }
    raw.push_back(std::move(e));
  });
  return raw;
}

/// The targets to judge against: the caller's, else the manifest's requirement set, else the
/// requirements the monitors reported (bounds unknown).
RequirementTargets SettleTargets(const ResultStore& store, const CampaignAnalysis& a,
                                 const std::optional<RequirementTargets>& targets,
                                 SeenRequirements& seen) {
  if (targets) return *targets;
  RequirementTargets t;
  if (a.campaign.requirements) {
    t.origin = store.path() + " (manifest config.requirements)";
    t.confidence = a.campaign.requirements->confidence;
    t.requirements = a.campaign.requirements->requirements;
    return t;
  }
  t.origin = store.path() + " (verdicts; no requirement set in the manifest)";
  for (const auto& id : seen.ids) {
    RequirementTarget rt;
    rt.id = id;
    rt.monitor = seen.meta[id].first;
    rt.definition = {{"id", id}, {"monitor", rt.monitor}};
    t.requirements.push_back(std::move(rt));
  }
  return t;
}

/// One empty summary per target, checked against what the episodes' verdicts name.
void AddRequirements(const ResultStore& store, const RequirementTargets& t,
                     const SeenRequirements& seen, bool any_episode, CampaignAnalysis& a) {
  a.confidence = t.confidence;
  a.requirements_origin = t.origin;
  for (const auto& rt : t.requirements) {
    const auto m = seen.meta.find(rt.id);
    if (any_episode && m == seen.meta.end())
      throw InputError(t.origin + ": requirement '" + rt.id + "' has no verdict in any episode of " +
                       store.path() + " (a requirement set for another campaign?)");
    if (m != seen.meta.end() && !rt.monitor.empty() && m->second.first != rt.monitor)
      throw InputError(t.origin + ": requirement '" + rt.id + "' names monitor '" + rt.monitor +
                       "' but " + store.path() + " judged it with '" + m->second.first + "'");
    RequirementSummary s;
    s.target = rt;
    if (s.target.monitor.empty() && m != seen.meta.end()) s.target.monitor = m->second.first;
    s.unit = m != seen.meta.end() ? m->second.second : "";
    s.worst_margin = kInf;
    a.requirements.push_back(std::move(s));
  }
}

/// The running tallies across episodes that are not part of a summary.
struct Tally {
  double worst_normalised{kInf};
  std::map<std::size_t, std::vector<double>> violation_times;  // requirement -> first violations
};

/// Judges requirement `s` (column j) on one episode's verdict `v` (null: no verdict).
void JudgeOutcome(const Verdict* v, std::size_t j, std::int64_t index, RequirementSummary& s,
                  RequirementOutcome& o, Tally& tally, CampaignAnalysis& a) {
  ++s.n;
  if (!v) {
    o.present = false;
    o.failed = true;
    o.worst_margin = kInf;
    ++s.missing;
  } else {
    o.present = true;
    o.failed = !v->passed;
    o.worst_margin = v->worst_margin;
    o.t_worst_s = v->t_worst_s;
    o.char_scale = v->char_scale;
    o.first_violation_s = v->first_violation_s;
    o.violation_duration_s = v->violation_duration_s;
    if (v->worst_margin < s.worst_margin) {
      s.worst_margin = v->worst_margin;
      s.worst_episode = index;
      s.t_worst_s = v->t_worst_s;
    }
    const double scale = v->char_scale > 0.0 ? v->char_scale : 1.0;
    const double normalised = v->worst_margin / scale;
    if (std::isfinite(normalised) && normalised < tally.worst_normalised) {
      tally.worst_normalised = normalised;
      a.worst_episode = index;
    }
    if (v->first_violation_s) {
      tally.violation_times[j].push_back(*v->first_violation_s);
      if (!s.earliest_violation_s || *v->first_violation_s < *s.earliest_violation_s) {
        s.earliest_violation_s = v->first_violation_s;
        s.earliest_violation_episode = index;
      }
    }
  }
  if (o.failed) {
    ++s.k;
    s.failing_episodes.push_back(index);
  }
}

/// Counts every episode into the campaign's and the requirements' tallies.
Tally TallyEpisodes(std::vector<RawEpisode>& raw, CampaignAnalysis& a) {
  Tally tally;
  for (auto& e : raw) {
    EpisodeDigest& d = e.digest;
    ++a.n;
    ++a.status_counts[StatusName(d.status)];
    if (d.fell) ++a.falls;
    if (d.survived) ++a.survived;
    if (d.fell && !d.fall_push) ++a.unattributed_falls;
    d.outcomes.resize(a.requirements.size());
    for (std::size_t j = 0; j < a.requirements.size(); ++j) {
      RequirementSummary& s = a.requirements[j];
      const auto v = std::find_if(e.verdicts.begin(), e.verdicts.end(), [&](const Verdict& x) {
        return x.requirement_id == s.target.id;
      });
      JudgeOutcome(v == e.verdicts.end() ? nullptr : &*v, j, d.index, s, d.outcomes[j], tally, a);
    }
    a.episodes.push_back(std::move(d));
  }
  if (!a.worst_episode) {
    for (const auto& d : a.episodes)
      if (d.fell) {
        a.worst_episode = d.index;
        break;
      }
  }
  if (!a.worst_episode && !a.episodes.empty()) a.worst_episode = a.episodes.front().index;
  return tally;
}

/// A requirement's median first violation, confidence bounds and certification decision.
void Conclude(RequirementSummary& s, std::vector<double>& times, double confidence) {
  s.n_violation_times = static_cast<std::int64_t>(times.size());
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    const std::size_t m = times.size();
    s.median_violation_s = m % 2 == 1 ? times[m / 2] : 0.5 * (times[m / 2 - 1] + times[m / 2]);
  }
  s.upper_bound = stats::ClopperPearsonUpper(s.k, s.n, confidence);
  s.lower_bound = stats::ClopperPearsonLower(s.k, s.n, confidence);
  if (s.target.max_failure_probability) {
    const double p0 = *s.target.max_failure_probability;
    s.meets = s.upper_bound <= p0;
    s.decision = *s.meets ? stats::Decision::kMeets
                          : (s.lower_bound > p0 ? stats::Decision::kFails : stats::Decision::kInconclusive);
    s.failures_to_fail = stats::FailuresToExceed(s.n, p0, confidence);
    s.still_needed = stats::EpisodesStillNeeded(s.k, s.n, p0, confidence);
  }
}

}  // namespace

CampaignAnalysis Analyze(const ResultStore& store,
                         const std::optional<RequirementTargets>& targets) {
  CampaignAnalysis a;
  a.db_path = store.path();
  a.manifest = store.ReadManifest();
  a.campaign = DecodeStoredCampaign(a.manifest.config, store.path());
  a.kind = store.Kind();
  for (const char* s : {"ok", "solver_failure", "timeout"}) a.status_counts[s] = 0;

  SeenRequirements seen;
  std::vector<RawEpisode> raw = ReadEpisodes(store, seen);
  const RequirementTargets t = SettleTargets(store, a, targets, seen);
  AddRequirements(store, t, seen, !raw.empty(), a);
  Tally tally = TallyEpisodes(raw, a);
  for (std::size_t j = 0; j < a.requirements.size(); ++j)
    Conclude(a.requirements[j], tally.violation_times[j], a.confidence);
  a.survival_interval = stats::ClopperPearsonInterval(a.survived, a.n, a.confidence);
  return a;
}

CampaignAnalysis AnalyzeDatabase(const std::string& db_path,
                                 const std::optional<RequirementTargets>& targets) {
  const auto store = ResultStore::Open(db_path, true);
  return Analyze(*store, targets);
}

std::vector<double> ChooseImpulseEdges(const CampaignAnalysis& a, int bins) {
  double j_max = 0.0;
  bool any = false;
  for (const auto& e : a.episodes)
    for (const auto& p : e.pushes) {
      any = true;
      if (std::isfinite(p.impulse_Ns)) j_max = std::max(j_max, p.impulse_Ns);
    }
  if (!any || bins < 1) return {};
  double top = 1.0;
  if (j_max > 0.0) {
    // The smallest of 1, 2, 2.5, 5 × 10^m that is at least J_max.
    const double decade = std::pow(10.0, std::floor(std::log10(j_max)));
    top = 10.0 * decade;
    for (double step : {1.0, 2.0, 2.5, 5.0})
      if (step * decade >= j_max) {
        top = step * decade;
        break;
      }
  }
  std::vector<double> edges;
  for (int i = 0; i <= bins; ++i) edges.push_back(top * static_cast<double>(i) / bins);
  return edges;
}

std::size_t BinOf(const std::vector<double>& edges, double impulse_Ns) {
  if (edges.size() < 2) return 0;
  const std::size_t last = edges.size() - 2;
  const auto it = std::upper_bound(edges.begin(), edges.end(), impulse_Ns);
  if (it == edges.begin()) return 0;
  return std::min(last, static_cast<std::size_t>(it - edges.begin()) - 1);
}

namespace {
double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}
}  // namespace

FallWarnings FallLeadTimes(const CampaignAnalysis& a) {
  FallWarnings w;
  const std::size_t nr = a.requirements.size();
  w.warned_by.assign(nr, 0);
  std::vector<std::vector<double>> per(nr);
  std::vector<double> all;
  for (const EpisodeDigest& e : a.episodes) {
    if (!e.fell || !e.t_fall_s) continue;
    FallWarning f;
    f.episode = e.index;
    f.t_fall_s = *e.t_fall_s;
    std::optional<double> first;
    for (std::size_t j = 0; j < nr && j < e.outcomes.size(); ++j) {
      const RequirementOutcome& o = e.outcomes[j];
      if (!o.failed || !o.first_violation_s || !(*o.first_violation_s < *e.t_fall_s)) continue;
      ++w.warned_by[j];
      per[j].push_back(*e.t_fall_s - *o.first_violation_s);
      if (!first || *o.first_violation_s < *first) {
        first = o.first_violation_s;
        f.first_requirement = a.requirements[j].target.id;
      }
    }
    if (first) {
      f.lead_s = *e.t_fall_s - *first;
      all.push_back(*f.lead_s);
      ++w.warned;
    }
    w.falls.push_back(f);
  }
  for (std::size_t j = 0; j < nr; ++j) w.median_lead_s.push_back(Median(per[j]));
  if (!all.empty()) {
    w.min_lead_s = *std::min_element(all.begin(), all.end());
    w.max_lead_s = *std::max_element(all.begin(), all.end());
    w.median_lead_s_all = Median(all);
  }
  return w;
}

std::vector<BinCount> CountImpulseBins(const CampaignAnalysis& a, const std::vector<double>& edges) {
  std::vector<BinCount> out;
  if (edges.size() < 2) return out;
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    BinCount c;
    c.lo_Ns = edges[b];
    c.hi_Ns = edges[b + 1];
    out.push_back(c);
  }
  for (const auto& e : a.episodes) {
    std::set<std::size_t> hit;
    for (const auto& p : e.pushes) {
      if (e.fell && e.t_fall_s && p.t_s >= *e.t_fall_s) continue;  // after the fall
      hit.insert(BinOf(edges, p.impulse_Ns));
    }
    for (std::size_t b : hit) ++out[b].n;
    if (e.fall_push) {
      const std::size_t b = BinOf(edges, e.pushes[*e.fall_push].impulse_Ns);
      ++out[b].k;
      out[b].failing_episodes.push_back(e.index);
    }
  }
  for (auto& c : out) c.survival_interval = stats::ClopperPearsonInterval(c.n - c.k, c.n, a.confidence);
  return out;
}

nlohmann::json ProtocolOf(const StoredCampaign& campaign) {
  nlohmann::json p = campaign.protocol;
  // The options of the plant that ran belong to the protocol; another plant's do not (one
  // plant's robot spec section does not change another plant's run, nor its option section).
  // Which sections are whose, the plant registry says.
  const std::vector<PlantSectionNames>& plants = BuiltinPlantSections();
  for (const PlantSectionNames& ran : plants)
    if (ran.name == campaign.plant && !ran.options_key.empty()) {
      const auto it = campaign.sections.find(ran.options_key);
      p[ran.options_key] = it == campaign.sections.end() ? nlohmann::json(nullptr) : it->second;
    }
  // A section the running plant reads itself stays (two plants may read one section: gtx3 and
  // gtx3_mujoco both read `multibody:`).
  std::string ran_section;
  for (const PlantSectionNames& ran : plants)
    if (ran.name == campaign.plant) ran_section = ran.robot_section;
  if (p["plant"].is_string() && p["robot"].is_object())
    for (const auto& other : plants)
      if (other.name != campaign.plant && !other.robot_section.empty() && other.robot_section != ran_section)
        p["robot"].erase(other.robot_section);
  return p;
}

nlohmann::json ProtocolOf(const nlohmann::json& config) { return ProtocolOf(DecodeStoredCampaign(config, "config")); }

std::string ProtocolHash(const nlohmann::json& protocol) {
  return Sha256Hex(CanonicalJson(protocol));
}

namespace {
void DiffInto(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
              std::size_t limit, std::vector<std::string>* out) {
  if (out->size() >= limit || a == b) return;
  const std::string where = path.empty() ? "(root)" : path;
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
    for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
    for (const auto& k : keys) {
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!a.contains(k)) {
        if (out->size() < limit) out->push_back(sub + ": <absent> vs " + b[k].dump());
      } else if (!b.contains(k)) {
        if (out->size() < limit) out->push_back(sub + ": " + a[k].dump() + " vs <absent>");
      } else {
        DiffInto(a[k], b[k], sub, limit, out);
      }
    }
    return;
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size())
      out->push_back(where + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
                     " elements");
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      DiffInto(a[i], b[i], path + "[" + std::to_string(i) + "]", limit, out);
    return;
  }
  out->push_back(where + ": " + a.dump() + " vs " + b.dump());
}
}  // namespace

std::vector<std::string> DiffJson(const nlohmann::json& a, const nlohmann::json& b,
                                  std::size_t limit) {
  std::vector<std::string> out;
  DiffInto(a, b, "", limit, &out);
  return out;
}

}  // namespace gaitproof
