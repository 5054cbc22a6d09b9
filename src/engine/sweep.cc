#include "engine/sweep.h"

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "engine/episode.h"

namespace gaitproof {

namespace {

/// The most points a sweep may have. Every point is loaded and validated as a campaign when the
/// sweep is loaded (2-3 ms each in a Release build, 20-40 ms under the sanitizers, a plant
/// build each); a grid past this is a typo in a count, or a sensitivity study rather than a
/// sweep. To be raised when a point's validation no longer re-reads the whole campaign.
constexpr std::int64_t kMaxSweepPoints = 100;

std::string Number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

/// `path` without a leading '-' (the negation mark) and whether it had one.
std::string StripSign(const std::string& path, bool* negate) {
  *negate = !path.empty() && path[0] == '-';
  return *negate ? path.substr(1) : path;
}

/// The campaign at `values` from its resolved JSON without the sweep (computed once per grid).
Campaign CampaignAtBase(const Campaign& c, const nlohmann::json& base, const std::vector<double>& values,
                        const std::string& origin, const std::string& label);

}  // namespace

void SweepAxis::LoadSweepAxis(const ConfigNode& n, const std::string& path, const std::vector<double>& range,
                              std::int64_t count) {
  const bool has_path = static_cast<bool>(n.node()["path"]);
  const bool has_paths = static_cast<bool>(n.node()["paths"]);
  if (has_path == has_paths)
    n.Fail(has_path ? "expected one of 'path' and 'paths', not both"
                    : "missing 'path' (the parameter the axis sets) or 'paths' (several set to the same value)");
  if (has_path) paths = {path};
  if (paths.empty()) n.Child("paths").Fail("expected at least one path");
  for (std::size_t j = 0; j < paths.size(); ++j) {
    bool negate = false;
    const std::string p = StripSign(paths[j], &negate);
    if (p.empty())
      (has_path ? n.Child("path") : n.Child("paths").Element(j)).Fail("expected a parameter path such as 'faults[0].pulse_s'");
  }
  const bool has_values = static_cast<bool>(n.node()["values"]);
  const bool has_range = static_cast<bool>(n.node()["range"]);
  if (has_values == has_range)
    n.Fail(has_values ? "expected one of 'values' and 'range', not both"
                      : "missing 'values' (a list) or 'range' [lo, hi] with 'count'");
  if (has_range) {
    if (range.size() != 2) n.Child("range").Fail("expected [lo, hi]");
    if (!(range[0] < range[1])) n.Child("range").Fail("expected lo < hi");
    if (!n.node()["count"]) n.Fail("missing 'count' (the number of values in 'range', at least 2)");
    if (count < 2) n.Child("count").Fail("expected at least 2 values (one value is not a sweep: set the parameter in the campaign)");
    values.clear();
    for (std::int64_t k = 0; k < count; ++k)
      values.push_back(k == count - 1 ? range[1]
                                      : range[0] + (range[1] - range[0]) * static_cast<double>(k) /
                                                       static_cast<double>(count - 1));
  } else {
    if (n.node()["count"]) n.Child("count").Fail("'count' goes with 'range', not with 'values'");
    if (values.size() < 2)
      n.Child("values").Fail("expected at least 2 values (one value is not a sweep: set the parameter in the campaign)");
  }
  std::set<double> seen;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) n.Child(has_range ? "range" : "values").Fail("expected finite values");
    if (!seen.insert(values[k]).second)
      n.Child("values").Element(k).Fail("the value " + Number(values[k]) + " appears twice");
  }
  if (name.empty()) {
    bool negate = false;
    name = StripSign(paths[0], &negate);
  }
}

void SetJsonPath(nlohmann::json* doc, const std::string& path, double value, bool scale) {
  nlohmann::json& at = JsonAtPath(*doc, path, true);
  if (scale) {
    // A number, or a distribution ({fixed: v}, {uniform: [a, b]}, {normal: {mean, std, min,
    // max}}, {choice: [...]}): every number in it scaled, i.e. the random variable scaled.
    const bool distribution = at.is_object() && at.size() == 1 &&
                              (at.contains("fixed") || at.contains("uniform") || at.contains("normal") || at.contains("choice"));
    if (!at.is_number() && !distribution)
      throw std::invalid_argument("'" + path + "' is " + (at.is_null() ? "not set" : "neither a number nor a distribution") +
                                  ": a scaled axis multiplies the campaign's own value there");
    std::function<void(nlohmann::json&)> mul = [&](nlohmann::json& j) {
      if (j.is_number()) {
        j = j.get<double>() * value;
      } else if (j.is_structured()) {
        for (auto& e : j) mul(e);
      }
    };
    mul(at);
    return;
  }
  if (!(at.is_null() || at.is_number() || at.is_object()))
    throw std::invalid_argument("'" + path + "' is " + (at.is_array() ? "a list" : "not a number") +
                                ": name one of its elements or a numeric parameter");
  // A distribution ({uniform: ...}) set to a number becomes that fixed value.
  at = value;
}

std::int64_t SweepPointCount(const Campaign& c) {
  std::int64_t n = 1;
  for (const auto& a : c.sweep) n *= static_cast<std::int64_t>(a.values.size());
  return n;
}

std::int64_t TotalEpisodes(const Campaign& c) { return c.episodes * SweepPointCount(c); }

nlohmann::json SweepValuesJson(const Campaign& c, const std::vector<double>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < c.sweep.size() && k < values.size(); ++k) j[c.sweep[k].name] = values[k];
  return j;
}

std::vector<SweepPoint> SweepPoints(const Campaign& c, const std::string& origin) {
  auto fail = [&](const std::string& key, const std::string& what) -> void {
    throw InputError(origin + ": key '" + key + "': " + what);
  };
  std::set<std::string> names, paths;
  double points = 1.0;
  for (std::size_t k = 0; k < c.sweep.size(); ++k) {
    const SweepAxis& a = c.sweep[k];
    const std::string key = "sweep[" + std::to_string(k) + "]";
    if (!names.insert(a.name).second) fail(key + ".name", "the axis name '" + a.name + "' is used twice");
    for (std::size_t j = 0; j < a.paths.size(); ++j) {
      bool negate = false;
      const std::string p = StripSign(a.paths[j], &negate);
      const std::string pkey = key + ".paths[" + std::to_string(j) + "]";
      if (!paths.insert(p).second) fail(pkey, "'" + p + "' is set by two axes or twice by one");
      const std::string root = p.substr(0, p.find_first_of(".["));
      for (const char* forbidden : {"name", "description", "plant", "episodes", "seed", "sweep"})
        if (root == forbidden)
          fail(pkey, "'" + root + "' cannot be swept (" +
                         (root == "seed" || root == "episodes"
                              ? std::string("every point runs the same episodes with the same seed: that is what pairs them")
                              : std::string("it names or shapes the run, not the robot or its faults")) + ")");
    }
    points *= static_cast<double>(a.values.size());
  }
  if (points > static_cast<double>(kMaxSweepPoints))
    fail("sweep", "the grid has " + Number(points) + " points; at most " + std::to_string(kMaxSweepPoints) + " are allowed");
  if (points * static_cast<double>(c.episodes) > 1e12)
    fail("sweep", "points x episodes = " + Number(points * static_cast<double>(c.episodes)) + " exceeds 1e12 rows");

  const std::int64_t n = SweepPointCount(c);
  nlohmann::json base = ResolvedJson(c);
  base.erase("sweep");
  std::vector<SweepPoint> out;
  out.reserve(static_cast<std::size_t>(n));
  for (std::int64_t p = 0; p < n; ++p) {
    SweepPoint point;
    point.index = p;
    // Row-major: the last axis varies fastest.
    std::int64_t rest = p;
    point.values.assign(c.sweep.size(), 0.0);
    for (std::size_t k = c.sweep.size(); k-- > 0;) {
      const auto m = static_cast<std::int64_t>(c.sweep[k].values.size());
      point.values[k] = c.sweep[k].values[static_cast<std::size_t>(rest % m)];
      rest /= m;
    }
    point.campaign = CampaignAtBase(c, base, point.values, origin, "sweep point " + std::to_string(p));
    out.push_back(std::move(point));
  }
  return out;
}

Campaign CampaignAt(const Campaign& c, const std::vector<double>& values, const std::string& origin,
                    const std::string& label) {
  nlohmann::json base = ResolvedJson(c);
  base.erase("sweep");
  return CampaignAtBase(c, base, values, origin, label);
}

namespace {

Campaign CampaignAtBase(const Campaign& c, const nlohmann::json& base, const std::vector<double>& values,
                        const std::string& origin, const std::string& label) {
  auto fail = [&](const std::string& key, const std::string& what) -> void {
    throw InputError(origin + ": key '" + key + "': " + what);
  };
  if (values.size() != c.sweep.size())
    throw std::invalid_argument("CampaignAt: " + std::to_string(values.size()) + " values for " +
                                std::to_string(c.sweep.size()) + " axes");
  nlohmann::json doc = base;
  std::string where;
  std::string absent_key;  // the first path whose last key the resolved campaign does not have
  for (std::size_t k = 0; k < c.sweep.size(); ++k) {
    where += (where.empty() ? "" : ", ") + c.sweep[k].name + " = " + Number(values[k]);
    for (std::size_t j = 0; j < c.sweep[k].paths.size(); ++j) {
      bool negate = false;
      const std::string path = StripSign(c.sweep[k].paths[j], &negate);
      const std::string key = "sweep[" + std::to_string(k) + "].paths[" + std::to_string(j) + "]";
      if (absent_key.empty()) {
        try {
          (void)JsonAtPath(static_cast<const nlohmann::json&>(base), path);
        } catch (const std::invalid_argument&) {
          absent_key = key + "' ('" + path;
        }
      }
      try {
        SetJsonPath(&doc, path, negate ? -values[k] : values[k], c.sweep[k].scale);
      } catch (const std::invalid_argument& e) {
        fail(key, "'" + path + "' is not a parameter of the campaign: " + e.what());
      }
    }
  }
  try {
    return LoadResolvedCampaign(doc, label + " (" + where + ")");
  } catch (const InputError& e) {
    // A key the resolved campaign lacks is a default the loader knows, or not a parameter.
    if (!absent_key.empty())
      fail(absent_key + "')", std::string("not a parameter of the campaign, or a value it refuses: ") + e.what());
    fail("sweep", std::string("the campaign refuses ") + e.what());
  }
  throw std::logic_error("unreachable");
}

}  // namespace

void MarkSweepRow(const Campaign& c, const SweepPoint& p, std::int64_t episode, EpisodeResult* r) {
  r->index = p.index * c.episodes + episode;
  r->origin = EpisodeOrigin::Sampled(r->index);
  SweepRecord s;
  s.point = p.index;
  s.episode = episode;
  for (std::size_t k = 0; k < c.sweep.size() && k < p.values.size(); ++k) s.values[c.sweep[k].name] = p.values[k];
  r->params.sweep = std::move(s);
}

}  // namespace gaitproof
