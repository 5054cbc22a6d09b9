#include "store/stored_campaign.h"

#include <set>
#include <stdexcept>

#include "core/config.h"
#include "core/error.h"

namespace gaitproof {

namespace {

using json = nlohmann::json;

json Member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? json(nullptr) : *it;
}

/// A text section: the string, or its JSON when it is something else; "" when absent.
std::string Text(const json& j, const char* key) {
  const json v = Member(j, key);
  if (v.is_null() && !(j.is_object() && j.contains(key))) return "";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string ControllerKind(const json& controller) {
  if (controller.is_object() && controller.contains("kind") && controller["kind"].is_string())
    return controller["kind"].get<std::string>();
  if (controller.is_string()) return controller.get<std::string>();
  return "";
}

FootSpec FootOf(const json& robot) {
  FootSpec foot;
  const json f = Member(robot, "foot");
  if (!f.is_object()) return foot;
  try {
    LoadValue(ParseYamlText(f.dump(), "config robot.foot"), foot, Range::Any());
  } catch (const InputError&) {
    foot = FootSpec{};
  }
  return foot;
}

std::optional<LimitsSpec> LimitsOf(const json& limits) {
  if (!limits.is_object()) return std::nullopt;
  LimitsSpec l;
  try {
    LoadValue(ParseYamlText(limits.dump(), "config robot.limits"), l, Range::Any());
  } catch (const InputError&) {
    return std::nullopt;
  }
  return l;
}

std::optional<double> OwnValue(const json& config, const StoredSweepAxis& axis) {
  if (axis.scale) return 1.0;
  if (axis.paths.empty()) return std::nullopt;
  std::string path = axis.paths[0];
  const bool negate = !path.empty() && path[0] == '-';
  if (negate) path = path.substr(1);
  try {
    const json& v = JsonAtPath(config, path);
    if (!v.is_number()) return std::nullopt;
    return negate ? -v.get<double>() : v.get<double>();
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

std::vector<StoredSweepAxis> SweepOf(const json& config, const std::string& origin) {
  std::vector<StoredSweepAxis> axes;
  const json sweep = Member(config, "sweep");
  if (!sweep.is_array()) return axes;
  try {
    for (const auto& j : sweep) {
      StoredSweepAxis axis;
      axis.name = j.at("name").get<std::string>();
      axis.paths = j.at("paths").get<std::vector<std::string>>();
      axis.values = j.at("values").get<std::vector<double>>();
      axis.scale = j.value("scale", false);
      if (axis.values.empty()) throw InputError(origin + ": sweep axis '" + axis.name + "' has no values");
      axis.own_value = OwnValue(config, axis);
      axes.push_back(std::move(axis));
    }
  } catch (const json::exception& e) {
    throw InputError(origin + ": a malformed sweep in the stored campaign: " + e.what());
  }
  return axes;
}

/// The push length's first name: baselines written before it became `pulse_s` hash it so.
json FaultsForProtocol(json faults) {
  if (faults.is_array())
    for (auto& f : faults)
      if (f.is_object() && f.contains("pulse_s") && !f.contains("duration_s")) {
        f["duration_s"] = f["pulse_s"];
        f.erase("pulse_s");
      }
  return faults;
}

json ProtocolSections(const json& config) {
  json p = json::object();
  for (const char* key : {"plant", "plant_options", "gait", "duration_s", "seed"}) p[key] = Member(config, key);
  p["faults"] = FaultsForProtocol(Member(config, "faults"));
  json robot = Member(config, "robot");
  if (robot.is_object()) {
    robot.erase("limits");
    robot.erase("name");
  }
  p["robot"] = robot;
  json reqs = json::array();
  const json set = Member(config, "requirements");
  if (set.is_object() && set.contains("requirements") && set["requirements"].is_array()) {
    for (auto r : set["requirements"]) {
      if (r.is_object()) {
        r.erase("max_failure_probability");
        r.erase("description");
      }
      reqs.push_back(r);
    }
  }
  p["requirements"] = reqs;
  return p;
}

}  // namespace

StoredRequirementSet DecodeRequirementSet(const json& set, const std::string& origin) {
  if (!set.is_object())
    throw InputError(origin + ": expected a requirement set object {confidence, requirements}");
  StoredRequirementSet t;
  if (set.contains("confidence")) {
    const auto& c = set["confidence"];
    if (!c.is_number() || !(c.get<double>() > 0.0 && c.get<double>() < 1.0))
      throw InputError(origin + ": key 'confidence': expected a number in (0, 1)");
    t.confidence = c.get<double>();
  }
  const auto it = set.find("requirements");
  if (it == set.end() || !it->is_array() || it->empty())
    throw InputError(origin + ": key 'requirements': expected a non-empty list of requirements");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const auto& r = (*it)[i];
    const std::string key = "requirements[" + std::to_string(i) + "]";
    if (!r.is_object()) throw InputError(origin + ": key '" + key + "': expected a map");
    StoredRequirement target;
    if (!r.contains("id") || !r["id"].is_string() || r["id"].get<std::string>().empty())
      throw InputError(origin + ": key '" + key + ".id': expected a non-empty string");
    target.id = r["id"].get<std::string>();
    if (!ids.insert(target.id).second)
      throw InputError(origin + ": key '" + key + ".id': duplicate id '" + target.id + "'");
    if (r.contains("monitor")) {
      if (!r["monitor"].is_string()) throw InputError(origin + ": key '" + key + ".monitor': expected a string");
      target.monitor = r["monitor"].get<std::string>();
    }
    if (r.contains("max_failure_probability")) {
      const auto& p = r["max_failure_probability"];
      if (!p.is_number() || p.get<double>() < 0.0 || p.get<double>() > 1.0)
        throw InputError(origin + ": key '" + key + ".max_failure_probability': expected a number in [0, 1]");
      target.max_failure_probability = p.get<double>();
    }
    target.definition = r;
    t.requirements.push_back(std::move(target));
  }
  return t;
}

StoredCampaign DecodeStoredCampaign(const json& config, const std::string& origin) {
  StoredCampaign c;
  c.description = Text(config, "description");
  c.plant = Text(config, "plant");
  c.controller = Member(config, "controller");
  c.controller_kind = ControllerKind(c.controller);
  c.duration_s = Member(config, "duration_s");
  c.faults = Member(config, "faults");
  const json robot = Member(config, "robot");
  c.robot_limits = Member(robot, "limits");
  c.limits = LimitsOf(c.robot_limits);
  c.foot = FootOf(robot);
  const json set = Member(config, "requirements");
  if (set.is_object()) c.requirements = DecodeRequirementSet(set, origin + " (manifest config.requirements)");
  c.sweep = SweepOf(config, origin + " (manifest)");
  const json episodes = Member(config, "episodes");
  if (episodes.is_number_integer()) c.episodes = episodes.get<std::int64_t>();
  c.protocol = ProtocolSections(config);
  if (config.is_object())
    for (auto it = config.begin(); it != config.end(); ++it) c.sections[it.key()] = it.value();
  return c;
}

}  // namespace gaitproof
