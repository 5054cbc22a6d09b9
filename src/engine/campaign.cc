#include "engine/campaign.h"
#include "engine/sweep.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "control/controller.h"
#include "engine/faults.h"
#include "engine/plants.h"
#include "monitors/registry.h"
#include "monitors/stl_requirement.h"

namespace gaitproof {

// ---------------------------------------------------------------------------------------------
// Distribution

double Distribution::Sample(RandomStream& rng) const {
  if (kind == "fixed") return a;
  if (kind == "uniform") return rng.Uniform(a, b);
  if (kind == "normal") {
    // Truncation by resampling; Load guarantees the window holds real mass (checked there).
    for (int i = 0; i < 1000; ++i) {
      const double v = a + b * rng.Normal();
      if (v >= lo && v <= hi) return v;
    }
    return std::clamp(a, lo, hi);
  }
  if (kind == "choice") return choices[rng.UniformIndex(choices.size())];
  GP_CHECK(false, "unknown distribution kind " << kind);
  return 0.0;
}

double Distribution::Min() const {
  if (kind == "fixed") return a;
  if (kind == "uniform") return a;
  if (kind == "normal") return lo;
  return *std::min_element(choices.begin(), choices.end());
}

double Distribution::Max() const {
  if (kind == "fixed") return a;
  if (kind == "uniform") return b;
  if (kind == "normal") return hi;
  return *std::max_element(choices.begin(), choices.end());
}

void Distribution::Load(const ConfigNode& n) {
  *this = Distribution{};
  if (n.IsScalar()) {
    kind = "fixed";
    a = n.AsDouble();
    return;
  }
  n.ExpectMapWithKeys({"fixed", "uniform", "normal", "choice"});
  if (n.node().size() != 1)
    n.Fail("expected exactly one of fixed, uniform, normal, choice");
  if (n.node()["fixed"]) {
    kind = "fixed";
    a = n.Child("fixed").AsDouble();
  } else if (n.node()["uniform"]) {
    kind = "uniform";
    const ConfigNode u = n.Child("uniform");
    if (!u.IsSequence() || u.node().size() != 2) u.Fail("expected [lo, hi]");
    a = u.Element(0).AsDouble();
    b = u.Element(1).AsDouble();
    if (!(a <= b)) u.Fail("expected lo <= hi");
  } else if (n.node()["normal"]) {
    kind = "normal";
    const ConfigNode m = n.Child("normal");
    m.ExpectMapWithKeys({"mean", "std", "min", "max"});
    if (!m.node()["mean"] || !m.node()["std"]) m.Fail("expected mean and std");
    a = m.Child("mean").AsDouble();
    b = m.Child("std").AsDouble(Range::NonNegative());
    if (m.node()["min"]) lo = m.Child("min").AsDouble();
    if (m.node()["max"]) hi = m.Child("max").AsDouble();
    if (!(lo <= hi)) m.Fail("expected min <= max");
    // Resampling must terminate: the window must contain the mean or lie within 3 std of it.
    const double dist = a < lo ? lo - a : (a > hi ? a - hi : 0.0);
    if (dist > 3.0 * b) m.Fail("the [min, max] window lies more than 3 std from the mean");
  } else {
    kind = "choice";
    const ConfigNode c = n.Child("choice");
    if (!c.IsSequence() || c.node().size() == 0) c.Fail("expected a non-empty list of numbers");
    for (std::size_t i = 0; i < c.node().size(); ++i) choices.push_back(c.Element(i).AsDouble());
  }
}

nlohmann::json Distribution::ToJson() const {
  if (kind == "fixed") return {{"fixed", a}};
  if (kind == "uniform") return {{"uniform", {a, b}}};
  if (kind == "normal") {
    nlohmann::json j = {{"mean", a}, {"std", b}};
    if (std::isfinite(lo)) j["min"] = lo;
    if (std::isfinite(hi)) j["max"] = hi;
    return {{"normal", j}};
  }
  return {{"choice", choices}};
}

// ---------------------------------------------------------------------------------------------
// VectorDistribution

std::vector<double> VectorDistribution::Sample(RandomStream& rng, std::size_t n) const {
  std::vector<double> out;
  if (broadcast) {
    out.assign(n, components.front().Sample(rng));
  } else {
    for (const auto& d : components) out.push_back(d.Sample(rng));
  }
  return out;
}

void VectorDistribution::Load(const ConfigNode& n) {
  components.clear();
  if (n.IsSequence()) {
    if (n.node().size() == 0) n.Fail("expected a non-empty list of distributions");
    broadcast = false;
    for (std::size_t i = 0; i < n.node().size(); ++i) {
      Distribution d;
      d.Load(n.Element(i));
      components.push_back(d);
    }
    return;
  }
  broadcast = true;
  Distribution d;
  d.Load(n);
  components.push_back(d);
}

nlohmann::json VectorDistribution::ToJson() const {
  if (broadcast) return components.front().ToJson();
  nlohmann::json a = nlohmann::json::array();
  for (const auto& d : components) a.push_back(d.ToJson());
  return a;
}

// ---------------------------------------------------------------------------------------------
// References to other files

namespace {

// A copy of `n` made of fresh nodes: no marks, so an error inside it names its key path and the
// origin given, not a line of a file it did not come from. Scalars keep their text and tag.
YAML::Node FreshCopy(const YAML::Node& n) {
  if (n.IsMap()) {
    YAML::Node m(YAML::NodeType::Map);
    for (const auto& kv : n) m[kv.first.IsScalar() ? kv.first.Scalar() : YAML::Dump(kv.first)] = FreshCopy(kv.second);
    return m;
  }
  if (n.IsSequence()) {
    YAML::Node s(YAML::NodeType::Sequence);
    for (const auto& e : n) s.push_back(FreshCopy(e));
    return s;
  }
  if (n.IsScalar()) {
    YAML::Node v(n.Scalar());
    v.SetTag(n.Tag());
    return v;
  }
  return YAML::Node(YAML::NodeType::Null);
}

// `over` merged into `base`: maps key by key, any other value replaces. Keys of a map that are
// not scalars are refused by MapKey, naming `over_node`'s key.
YAML::Node Merged(const YAML::Node& base, const ConfigNode& over) {
  if (!over.IsMap() || !base.IsMap()) return FreshCopy(over.node());
  YAML::Node m = FreshCopy(base);
  std::set<std::string> seen;
  for (const auto& kv : over.node()) {
    const std::string key = MapKey(over, kv.first);
    if (!seen.insert(key).second) over.Child(key).Fail("duplicate key '" + key + "'");
    m[key] = base[key].IsDefined() ? Merged(base[key], over.Child(key)) : FreshCopy(kv.second);
  }
  return m;
}

}  // namespace

void RobotRef::Load(const ConfigNode& n) {
  if (n.IsScalar()) {
    const std::string path = ResolveRelative(n.file(), n.AsString());
    try {
      spec = LoadRobotSpec(path);
      ResolveRobotSpec(spec, path);  // the plant sections, by their plants
    } catch (const InputError& e) {
      n.Fail(std::string("in the file it names: ") + e.what());  // the campaign and the key, then the file's own error
    }
    return;
  }
  if (n.IsMap() && n.node()["file"].IsDefined()) {
    n.ExpectMapWithKeys({"file", "override"});
    const ConfigNode file = n.Child("file");
    if (!file.IsScalar()) file.Fail("expected the path of a robot spec file");
    const std::string path = ResolveRelative(n.file(), file.AsString());
    ConfigNode base = [&] {
      try {
        return LoadYamlNode(path);
      } catch (const InputError& e) {
        file.Fail(std::string("in the file it names: ") + e.what());
      }
    }();
    const ConfigNode over = n.Child("override");
    if (!over.IsNull() && !over.IsMap()) over.Fail("expected a map of the robot spec's keys to change");
    // Errors in the merged spec name the file, the campaign's key and the spec's own key path.
    const std::string origin = path + " with the override of " + n.file() + " (key '" + n.path() + ".override')";
    const ConfigNode merged(over.IsNull() ? FreshCopy(base.node()) : Merged(base.node(), over), origin, "");
    RobotSpec s;
    LoadValue(merged, s, Range::Any());
    s.Validate(origin);
    ResolveRobotSpec(s, origin);
    spec = s;
    return;
  }
  RobotSpec s;
  LoadValue(n, s, Range::Any());
  const std::string origin = n.file() + " (key '" + n.path() + "')";
  s.Validate(origin);
  ResolveRobotSpec(s, origin);
  spec = s;
}

nlohmann::json RobotRef::ToJson() const { return ResolveRobotSpec(spec, "robot spec"); }

void RequirementsRef::Load(const ConfigNode& n) {
  if (n.IsScalar()) {
    const std::string path = ResolveRelative(n.file(), n.AsString());
    try {
      const ConfigNode file = LoadYamlNode(path);
      RequirementSet s;
      LoadValue(file, s, Range::Any());
      CheckMonitorKinds(file);  // the kinds the monitor registry knows
      s.Validate(path);
      CheckFormulaSyntax(file, s);
      set = s;
      origin = path;
    } catch (const InputError& e) {
      n.Fail(std::string("in the file it names: ") + e.what());  // the campaign and the key, then the file's own error
    }
    return;
  }
  RequirementSet s;
  LoadValue(n, s, Range::Any());
  CheckMonitorKinds(n);
  s.Validate(n.file() + " (key '" + n.path() + "')");
  CheckFormulaSyntax(n, s);
  set = s;
}

// ---------------------------------------------------------------------------------------------
// Campaign

VelocityCommand Campaign::CommandAt(double t_s) const {
  for (const auto& g : gait)
    if (t_s < g.until_s) return {g.vx_mps, g.vy_mps, g.vyaw_radps};
  const auto& g = gait.back();
  return {g.vx_mps, g.vy_mps, g.vyaw_radps};
}

namespace {

[[noreturn]] void Fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw InputError(origin + ": key '" + key + "': " + what);
}

void ValidateCampaign(const Campaign& c, const std::string& origin) {
  if (c.name.empty()) Fail(origin, "name", "expected a non-empty name");
  for (char ch : c.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.'))
      Fail(origin, "name", "expected letters, digits, '-', '_' or '.' (it names the output folder)");
  c.plant_options.Validate(origin);
  if (c.gait.empty()) Fail(origin, "gait", "expected at least one velocity segment");
  const GaitParameters gp = DeriveGait(c.robot.spec);
  for (std::size_t i = 0; i < c.gait.size(); ++i) {
    const std::string key = "gait[" + std::to_string(i) + "]";
    if (i > 0 && !(c.gait[i].until_s > c.gait[i - 1].until_s))
      Fail(origin, key + ".until_s", "expected segments in increasing time order");
    if (std::abs(c.gait[i].vx_mps) > gp.vx_max * (1 + 1e-12))
      Fail(origin, key + ".vx_mps", "expected |vx| <= the robot's vx_max_mps " + std::to_string(gp.vx_max));
    if (std::abs(c.gait[i].vy_mps) > gp.vy_max * (1 + 1e-9))
      Fail(origin, key + ".vy_mps", "expected |vy| <= the robot's maximum lateral speed " + std::to_string(gp.vy_max));
    if (std::abs(c.gait[i].vyaw_radps) > gp.vyaw_max * (1 + 1e-12))
      Fail(origin, key + ".vyaw_radps", "expected |vyaw| <= the robot's vyaw_max_radps " + std::to_string(gp.vyaw_max));
  }
  if (!(c.controller.period_s < c.duration_s)) Fail(origin, "controller.period_s", "expected less than duration_s");
  // An episode runs llround(duration_s / period_s) control ticks. Past kMaxEpisodeTicks that
  // count is a typo, not a campaign: the paper's 20 s episode has 2,500 ticks, 1e7 ticks is
  // 22 simulated hours at 8 ms (minutes of wall time per LIPM episode, hours on the multibody
  // plant), and a count near 2^63 overflows the tick loop (an episode of 0 steps recorded as a
  // fall) while 1e-9 s periods would never end.
  const double ticks = c.duration_s / c.controller.period_s;
  if (!(ticks <= kMaxEpisodeTicks)) {
    std::ostringstream os;
    os.precision(6);
    os << "expected duration_s / controller.period_s <= " << kMaxEpisodeTicks
       << " control ticks per episode, got " << c.duration_s << " s / " << c.controller.period_s
       << " s = " << ticks << " ticks (raise controller.period_s or lower duration_s)";
    Fail(origin, "duration_s', 'controller.period_s", os.str());
  }

  if (c.episode_timeout_s < 0) Fail(origin, "episode_timeout_s", "expected >= 0 (0: no budget)");
  // The plant itself: a model file or an option combination it refuses fails here, before any
  // result is written, with the campaign named.
  std::unique_ptr<Plant> probe;
  try {
    probe = MakePlant(c);
  } catch (const InputError& e) {
    throw InputError(origin + ": plant '" + c.plant + "': " + e.what());
  }
  ValidateFaults(c, origin, *probe);
  // Formula bounds need the control period.
  CheckFormulaBounds(c.requirements.set, c.controller.period_s,
                     c.requirements.origin.empty() || c.requirements.origin == origin
                         ? origin : origin + ": requirements file " + c.requirements.origin);
  // The episode's start as the runner makes it (controller, monitors, nominal initial state),
  // so that what an episode would refuse is refused here, with the campaign named.
  try {
    const std::unique_ptr<Controller> controller = MakeController(c.controller, c.robot.spec);
    const std::vector<std::unique_ptr<Monitor>> monitors = MakeMonitors(c.requirements.set, c.robot.spec, c.controller.period_s);
    const InitialState init = controller->NominalStart(c.CommandAt(0.0));
    if (!(std::isfinite(init.com_A.x()) && std::isfinite(init.com_A.y()) && std::isfinite(init.com_vel_A.x()) &&
          std::isfinite(init.com_vel_A.y())))
      Fail(origin, "robot", "the controller's nominal start from this robot spec and gait[0] is not finite");
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind(origin, 0) == 0) throw;
    throw InputError(origin + ": key 'robot': " + what);
  }
  // Every point of a sweep is a campaign of its own, validated as one.
  if (!c.sweep.empty()) (void)SweepPoints(c, origin);
}

}  // namespace

Campaign LoadCampaign(const std::string& file) {
  Campaign c = LoadYamlFile<Campaign>(file);
  ValidateCampaign(c, file);
  return c;
}

Campaign LoadResolvedCampaign(const nlohmann::json& resolved, const std::string& origin) {
  Campaign c;
  // Manifests written before a push's length was renamed `pulse_s` call it `duration_s`.
  nlohmann::json upgraded = resolved;
  if (upgraded.is_object() && upgraded.contains("faults") && upgraded["faults"].is_array())
    for (auto& f : upgraded["faults"])
      if (f.is_object() && f.contains("duration_s") && !f.contains("pulse_s")) {
        f["pulse_s"] = f["duration_s"];
        f.erase("duration_s");
      }
  LoadValue(ParseYamlText(upgraded.dump(), origin), c, Range::Any());
  ValidateCampaign(c, origin);
  return c;
}

nlohmann::json ResolvedJson(const Campaign& c) { return ToJson(c); }

std::string ConfigHash(const Campaign& c) { return Sha256Hex(CanonicalJson(ResolvedJson(c))); }

}  // namespace gaitproof
