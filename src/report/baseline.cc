#include "report/baseline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "report/io.h"

namespace gaitproof {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A JSON list of the values, null for the non-finite ones.
nlohmann::json NumbersOrNull(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return out;
}

nlohmann::json Member(const nlohmann::json& config, const char* key) {
  if (!config.is_object()) return nullptr;
  const auto it = config.find(key);
  return it == config.end() ? nlohmann::json(nullptr) : *it;
}

/// Strict accessors for the baseline file: every failure names the file and the key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(file_ + ": key '" + key + "': expected " + what +
                     " (is this a baseline written by `gaitproof report --baseline`?)");
  }
  const nlohmann::json& Get(const nlohmann::json& o, const std::string& path, const char* key) const {
    if (!o.is_object() || !o.contains(key)) Fail(path + key, "to be present");
    return o[key];
  }
  std::int64_t Count(const nlohmann::json& o, const std::string& path, const char* key) const {
    const auto& v = Get(o, path, key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0) Fail(path + key, "a non-negative integer");
    return v.get<std::int64_t>();
  }
  double Number(const nlohmann::json& o, const std::string& path, const char* key) const {
    const auto& v = Get(o, path, key);
    if (!v.is_number()) Fail(path + key, "a number");
    return v.get<double>();
  }
  std::string String(const nlohmann::json& o, const std::string& path, const char* key) const {
    const auto& v = Get(o, path, key);
    if (!v.is_string()) Fail(path + key, "a string");
    return v.get<std::string>();
  }
  std::vector<std::int64_t> Indices(const nlohmann::json& o, const std::string& path,
                                    const char* key) const {
    const auto& v = Get(o, path, key);
    if (!v.is_array()) Fail(path + key, "a list of episode indices");
    std::vector<std::int64_t> out;
    for (const auto& e : v) {
      if (!e.is_number_integer() || e.get<std::int64_t>() < 0)
        Fail(path + key, "a list of non-negative integer episode indices");
      out.push_back(e.get<std::int64_t>());
    }
    std::sort(out.begin(), out.end());
    if (std::adjacent_find(out.begin(), out.end()) != out.end()) Fail(path + key, "distinct indices");
    return out;
  }

 private:
  std::string file_;
};

}  // namespace

nlohmann::json IndexRuns(const std::vector<std::int64_t>& ascending) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < ascending.size();) {
    std::size_t j = i;
    while (j + 1 < ascending.size() && ascending[j + 1] == ascending[j] + 1) ++j;
    runs.push_back({ascending[i], ascending[j]});
    i = j + 1;
  }
  return runs;
}

nlohmann::json BaselineJson(const CampaignAnalysis& a) {
  const RunSide s = SideFromAnalysis(a);
  nlohmann::json j;
  j["format"] = "gaitproof-baseline-1";
  j["campaign"] = s.campaign;
  j["database"] = a.db_path;
  j["config_hash"] = s.config_hash;
  j["code_version"] = s.code_version;
  j["created_utc"] = a.manifest.created_utc;
  j["controller"] = s.controller;
  j["robot_limits"] = s.robot_limits;
  j["protocol"] = s.protocol;
  j["protocol_hash"] = s.protocol_hash;
  j["confidence"] = s.confidence;
  j["episodes"] = {{"n", a.n},
                   {"indices", IndexRuns(s.indices)},
                   {"falls", a.falls},
                   {"survived", a.survived},
                   {"status", a.status_counts}};
  nlohmann::json reqs = nlohmann::json::array();
  for (const auto& r : s.requirements) {
    reqs.push_back({{"id", r.id},
                    {"monitor", r.monitor},
                    {"unit", r.unit},
                    {"k", r.k},
                    {"n", r.n},
                    {"missing", r.missing},
                    {"worst_margin", r.worst_margin ? nlohmann::json(*r.worst_margin) : nlohmann::json(nullptr)},
                    {"worst_episode", r.worst_episode ? nlohmann::json(*r.worst_episode) : nlohmann::json(nullptr)},
                    {"failing_episodes", r.failing_episodes},
                    {"episode_worst_margin", NumbersOrNull(r.episode_worst_margin)},
                    {"episode_violation_fraction", NumbersOrNull(r.episode_violation_fraction)}});
  }
  j["requirements"] = std::move(reqs);
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : s.bins)
    bins.push_back({{"lo_Ns", b.lo_Ns}, {"hi_Ns", b.hi_Ns}, {"n", b.n}, {"k", b.k},
                    {"failing_episodes", b.failing_episodes}});
  j["impulse_bins"] = {{"edges_Ns", s.edges_Ns}, {"bins", std::move(bins)}};
  return j;
}

RunSide SideFromAnalysis(const CampaignAnalysis& a) {
  RunSide s;
  s.source = a.db_path;
  s.from_database = true;
  s.campaign = a.manifest.campaign_name;
  s.config_hash = a.manifest.config_hash;
  s.code_version = a.manifest.code_version;
  s.controller = a.campaign.controller;
  s.robot_limits = a.campaign.robot_limits;
  s.protocol = ProtocolOf(a.campaign);
  s.protocol_hash = ProtocolHash(s.protocol);
  s.confidence = a.confidence;
  for (const auto& e : a.episodes) s.indices.push_back(e.index);
  s.falls = a.falls;
  s.survived = a.survived;
  for (const auto& r : a.requirements) {
    RunSide::Requirement q;
    q.id = r.target.id;
    q.monitor = r.target.monitor;
    q.unit = r.unit;
    q.k = r.k;
    q.n = r.n;
    q.missing = r.missing;
    if (std::isfinite(r.worst_margin)) q.worst_margin = r.worst_margin;
    q.worst_episode = r.worst_episode;
    q.failing_episodes = r.failing_episodes;
    const std::size_t j = s.requirements.size();
    for (const auto& e : a.episodes) {
      const RequirementOutcome& o = e.outcomes[j];
      const bool ok = o.present && std::isfinite(o.worst_margin);
      q.episode_worst_margin.push_back(ok ? o.worst_margin : kNaN);
      q.episode_violation_fraction.push_back(o.present && e.sim_time_s > 0.0 ? o.violation_duration_s / e.sim_time_s
                                                                             : kNaN);
    }
    s.requirements.push_back(std::move(q));
  }
  s.edges_Ns = ChooseImpulseEdges(a);
  s.bins = CountImpulseBins(a, s.edges_Ns);
  return s;
}

RunSide LoadBaselineJson(const std::string& file) {
  const std::string text = ReadWholeFile(file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number too large
    throw InputError(file + ": not valid JSON (" + e.what() +
                     "); expected a baseline written by `gaitproof report --baseline`");
  }
  const Reader rd(file);
  if (!j.is_object()) rd.Fail("(root)", "a JSON object");
  if (rd.String(j, "", "format") != "gaitproof-baseline-1")
    rd.Fail("format", "\"gaitproof-baseline-1\"");
  RunSide s;
  s.source = file;
  s.campaign = rd.String(j, "", "campaign");
  s.config_hash = rd.String(j, "", "config_hash");
  s.code_version = j.contains("code_version") && j["code_version"].is_string()
                       ? j["code_version"].get<std::string>() : "";
  s.controller = Member(j, "controller");
  s.robot_limits = Member(j, "robot_limits");
  s.protocol = rd.Get(j, "", "protocol");
  if (!s.protocol.is_object()) rd.Fail("protocol", "an object");
  s.protocol_hash = rd.String(j, "", "protocol_hash");
  if (ProtocolHash(s.protocol) != s.protocol_hash)
    rd.Fail("protocol_hash", "the SHA-256 of the stored protocol (the file was edited by hand?)");
  s.confidence = rd.Number(j, "", "confidence");
  if (!(s.confidence > 0.0 && s.confidence < 1.0)) rd.Fail("confidence", "a number in (0, 1)");

  const auto& ep = rd.Get(j, "", "episodes");
  const std::int64_t n = rd.Count(ep, "episodes.", "n");
  const auto& runs = rd.Get(ep, "episodes.", "indices");
  if (!runs.is_array()) rd.Fail("episodes.indices", "a list of [first, last] runs");
  // The runs are checked against the episode count before any is expanded: a hand-edited
  // [[0, 9e15]] is refused, not allocated. A baseline with per-episode values bounds n by them.
  const nlohmann::json all_reqs = Member(j, "requirements");
  if (all_reqs.is_array())
    for (std::size_t i = 0; i < all_reqs.size(); ++i)
      for (const char* key : {"episode_worst_margin", "episode_violation_fraction"})
        if (all_reqs[i].is_object() && all_reqs[i].contains(key) &&
            (!all_reqs[i][key].is_array() || static_cast<std::int64_t>(all_reqs[i][key].size()) != n))
          rd.Fail("requirements[" + std::to_string(i) + "]." + key,
                  "a list of " + std::to_string(n) + " numbers or nulls (one per episode, episodes.n)");
  std::int64_t total = 0, last = -1;
  for (const auto& run : runs) {
    if (!run.is_array() || run.size() != 2 || !run[0].is_number_integer() ||
        !run[1].is_number_integer() || run[0].get<std::int64_t>() < 0 ||
        run[1].get<std::int64_t>() < run[0].get<std::int64_t>() || run[0].get<std::int64_t>() <= last)
      rd.Fail("episodes.indices", "ascending, disjoint [first, last] runs of indices");
    last = run[1].get<std::int64_t>();
    const std::int64_t len = last - run[0].get<std::int64_t>() + 1;  // no overflow: 0 <= first <= last
    if (len <= 0 || len > n - total)
      rd.Fail("episodes.indices", "runs holding " + std::to_string(n) + " indices in all (episodes.n), got more");
    total += len;
  }
  if (total != n) rd.Fail("episodes.indices", std::to_string(n) + " indices (episodes.n), got " + std::to_string(total));
  s.indices.reserve(static_cast<std::size_t>(n));
  for (const auto& run : runs)
    for (std::int64_t i = run[0].get<std::int64_t>(); i <= run[1].get<std::int64_t>(); ++i) s.indices.push_back(i);
  s.falls = rd.Count(ep, "episodes.", "falls");
  s.survived = rd.Count(ep, "episodes.", "survived");

  const auto& reqs = rd.Get(j, "", "requirements");
  if (!reqs.is_array()) rd.Fail("requirements", "a list");
  for (std::size_t i = 0; i < reqs.size(); ++i) {
    const std::string path = "requirements[" + std::to_string(i) + "].";
    const auto& r = reqs[i];
    RunSide::Requirement q;
    q.id = rd.String(r, path, "id");
    q.monitor = rd.String(r, path, "monitor");
    q.unit = r.contains("unit") && r["unit"].is_string() ? r["unit"].get<std::string>() : "";
    q.k = rd.Count(r, path, "k");
    q.n = rd.Count(r, path, "n");
    q.missing = r.contains("missing") ? rd.Count(r, path, "missing") : 0;
    if (q.k > q.n) rd.Fail(path + "k", "at most n");
    const auto& wm = rd.Get(r, path, "worst_margin");
    if (wm.is_number()) q.worst_margin = wm.get<double>();
    else if (!wm.is_null()) rd.Fail(path + "worst_margin", "a number or null");
    const auto& we = rd.Get(r, path, "worst_episode");
    if (we.is_number_integer()) q.worst_episode = we.get<std::int64_t>();
    else if (!we.is_null()) rd.Fail(path + "worst_episode", "an integer or null");
    q.failing_episodes = rd.Indices(r, path, "failing_episodes");
    if (static_cast<std::int64_t>(q.failing_episodes.size()) != q.k)
      rd.Fail(path + "failing_episodes", std::to_string(q.k) + " indices (k)");
    // Per-episode values (optional: older baselines have none).
    for (const auto& [key, out] : {std::make_pair("episode_worst_margin", &q.episode_worst_margin),
                                   std::make_pair("episode_violation_fraction", &q.episode_violation_fraction)}) {
      if (!r.contains(key)) continue;
      const auto& a = r[key];
      if (!a.is_array() || static_cast<std::int64_t>(a.size()) != n)
        rd.Fail(path + key, "a list of " + std::to_string(n) + " numbers or nulls (one per episode)");
      for (const auto& x : a) {
        if (x.is_number()) out->push_back(x.get<double>());
        else if (x.is_null()) out->push_back(kNaN);
        else rd.Fail(path + key, "a list of numbers or nulls");
      }
    }
    s.requirements.push_back(std::move(q));
  }

  const auto& ib = rd.Get(j, "", "impulse_bins");
  const auto& edges = rd.Get(ib, "impulse_bins.", "edges_Ns");
  if (!edges.is_array()) rd.Fail("impulse_bins.edges_Ns", "a list of numbers");
  for (const auto& e : edges) {
    if (!e.is_number()) rd.Fail("impulse_bins.edges_Ns", "a list of numbers");
    if (!s.edges_Ns.empty() && !(e.get<double>() > s.edges_Ns.back()))
      rd.Fail("impulse_bins.edges_Ns", "strictly ascending edges");
    s.edges_Ns.push_back(e.get<double>());
  }
  const auto& bins = rd.Get(ib, "impulse_bins.", "bins");
  if (!bins.is_array() || (s.edges_Ns.size() >= 2 && bins.size() + 1 != s.edges_Ns.size()) ||
      (s.edges_Ns.size() < 2 && !bins.empty()))
    rd.Fail("impulse_bins.bins", "one bin per pair of consecutive edges");
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const std::string path = "impulse_bins.bins[" + std::to_string(b) + "].";
    BinCount c;
    c.lo_Ns = s.edges_Ns[b];
    c.hi_Ns = s.edges_Ns[b + 1];
    c.n = rd.Count(bins[b], path, "n");
    c.k = rd.Count(bins[b], path, "k");
    if (c.k > c.n) rd.Fail(path + "k", "at most n");
    c.failing_episodes = rd.Indices(bins[b], path, "failing_episodes");
    c.survival_interval = stats::ClopperPearsonInterval(c.n - c.k, c.n, s.confidence);
    s.bins.push_back(std::move(c));
  }
  return s;
}

}  // namespace gaitproof
