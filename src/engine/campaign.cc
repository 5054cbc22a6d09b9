#include "engine/campaign.h"
#include "engine/sweep.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "control/controller.h"
#include "core/files.h"
#include "engine/faults.h"
#include "engine/plants.h"
#include "monitors/registry.h"
#include "monitors/stl_requirement.h"

namespace gaitproof {

// ---------------------------------------------------------------------------------------------
// Distribution

const char* Distribution::KindName() const {
  return std::visit(Overloaded{[](const dist::Fixed&) { return "fixed"; }, [](const dist::Uniform&) { return "uniform"; },
                               [](const dist::Normal&) { return "normal"; }, [](const dist::Choice&) { return "choice"; }},
                    law);
}

double Distribution::Sample(RandomStream& rng) const {
  return std::visit(Overloaded{[](const dist::Fixed& d) { return d.value; },
                               [&](const dist::Uniform& d) { return rng.Uniform(d.lo, d.hi); },
                               [&](const dist::Normal& d) {
                                 // Truncation by resampling; Load guarantees the window holds
                                 // real mass (checked there).
                                 for (int i = 0; i < 1000; ++i) {
                                   const double v = d.mean + d.std * rng.Normal();
                                   if (v >= d.min && v <= d.max) return v;
                                 }
                                 return std::clamp(d.mean, d.min, d.max);
                               },
                               [&](const dist::Choice& d) { return d.values[rng.UniformIndex(d.values.size())]; }},
                    law);
}

double Distribution::Min() const {
  return std::visit(Overloaded{[](const dist::Fixed& d) { return d.value; }, [](const dist::Uniform& d) { return d.lo; },
                               [](const dist::Normal& d) { return d.min; },
                               [](const dist::Choice& d) { return *std::min_element(d.values.begin(), d.values.end()); }},
                    law);
}

double Distribution::Max() const {
  return std::visit(Overloaded{[](const dist::Fixed& d) { return d.value; }, [](const dist::Uniform& d) { return d.hi; },
                               [](const dist::Normal& d) { return d.max; },
                               [](const dist::Choice& d) { return *std::max_element(d.values.begin(), d.values.end()); }},
                    law);
}

void Distribution::Load(const ConfigNode& n) {
  if (n.IsScalar()) {
    law = dist::Fixed{n.AsDouble()};
    return;
  }
  n.ExpectMapWithKeys({"fixed", "uniform", "normal", "choice"});
  if (n.node().size() != 1)
    n.Fail("expected exactly one of fixed, uniform, normal, choice");
  if (n.node()["fixed"]) {
    law = dist::Fixed{n.Child("fixed").AsDouble()};
  } else if (n.node()["uniform"]) {
    const ConfigNode u = n.Child("uniform");
    if (!u.IsSequence() || u.node().size() != 2) u.Fail("expected [lo, hi]");
    dist::Uniform d;
    d.lo = u.Element(0).AsDouble();
    d.hi = u.Element(1).AsDouble();
    if (!(d.lo <= d.hi)) u.Fail("expected lo <= hi");
    law = d;
  } else if (n.node()["normal"]) {
    const ConfigNode m = n.Child("normal");
    m.ExpectMapWithKeys({"mean", "std", "min", "max"});
    if (!m.node()["mean"] || !m.node()["std"]) m.Fail("expected mean and std");
    dist::Normal d;
    d.mean = m.Child("mean").AsDouble();
    d.std = m.Child("std").AsDouble(Range::NonNegative());
    if (m.node()["min"]) d.min = m.Child("min").AsDouble();
    if (m.node()["max"]) d.max = m.Child("max").AsDouble();
    if (!(d.min <= d.max)) m.Fail("expected min <= max");
    // Resampling must terminate: the window must contain the mean or lie within 3 std of it.
    const double gap = d.mean < d.min ? d.min - d.mean : (d.mean > d.max ? d.mean - d.max : 0.0);
    if (gap > 3.0 * d.std) m.Fail("the [min, max] window lies more than 3 std from the mean");
    law = d;
  } else {
    const ConfigNode c = n.Child("choice");
    if (!c.IsSequence() || c.node().size() == 0) c.Fail("expected a non-empty list of numbers");
    dist::Choice d;
    for (std::size_t i = 0; i < c.node().size(); ++i) d.values.push_back(c.Element(i).AsDouble());
    law = d;
  }
}

nlohmann::json Distribution::ToJson() const {
  return std::visit(Overloaded{[](const dist::Fixed& d) -> nlohmann::json { return {{"fixed", d.value}}; },
                               [](const dist::Uniform& d) -> nlohmann::json { return {{"uniform", {d.lo, d.hi}}}; },
                               [](const dist::Normal& d) -> nlohmann::json {
                                 nlohmann::json j = {{"mean", d.mean}, {"std", d.std}};
                                 if (std::isfinite(d.min)) j["min"] = d.min;
                                 if (std::isfinite(d.max)) j["max"] = d.max;
                                 return {{"normal", j}};
                               },
                               [](const dist::Choice& d) -> nlohmann::json { return {{"choice", d.values}}; }},
                    law);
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
// FaultSpec

namespace {

using WrittenFault = fault::Written;

/// A fault type: its name, the parameter keys it takes and those it needs, and its parameters
/// from what a file gave.
struct FaultType {
  const char* name;
  std::vector<std::string> allowed;
  std::vector<std::string> required;
  fault::Params (*make)(const WrittenFault&);
};

/// Every fault type, in the order of the `type` choices.
const std::vector<FaultType>& FaultTypes() {
  static const std::vector<FaultType> kTypes = {
      {"push", {"force_N", "pulse_s", "magnitude_N", "impulse_Ns", "direction_deg", "elevation_deg", "impulse_envelope", "profile"}, {},
       [](const WrittenFault& w) -> fault::Params { return w.push; }},
      {"off", {}, {}, [](const WrittenFault&) -> fault::Params { return fault::Off{false}; }},
      {"dropout", {}, {}, [](const WrittenFault&) -> fault::Params { return fault::Off{true}; }},
      {"stuck", {}, {}, [](const WrittenFault&) -> fault::Params { return fault::Stuck{}; }},
      {"bias", {"offset"}, {"offset"},
       [](const WrittenFault& w) -> fault::Params { return fault::Bias{w.offset.value_or(VectorDistribution{})}; }},
      {"scale", {"factor"}, {"factor"},
       [](const WrittenFault& w) -> fault::Params { return fault::Scale{w.factor.value_or(VectorDistribution{})}; }},
      {"noise", {"std"}, {"std"},
       [](const WrittenFault& w) -> fault::Params { return fault::Noise{w.noise_std.value_or(VectorDistribution{})}; }},
      {"delay", {"delay_s"}, {"delay_s"},
       [](const WrittenFault& w) -> fault::Params { return fault::Delay{w.delay_s.value_or(Distribution{})}; }},
      {"intermittent", {"period_s", "duty"}, {"period_s", "duty"},
       [](const WrittenFault& w) -> fault::Params {
         return fault::Intermittent{w.period_s.value_or(Distribution{}), w.duty.value_or(Distribution{})};
       }},
      {"non_finite", {}, {}, [](const WrittenFault&) -> fault::Params { return fault::NonFinite{}; }},
  };
  return kTypes;
}

/// The parameter keys a written fault gives (those that differ from absent), in the order
/// ValidateFaults reports them.
std::vector<std::string> GivenParameters(const WrittenFault& f) {
  std::vector<std::string> g;
  const WrittenFault d;
  if (ToJson(f.push.force_N) != ToJson(d.push.force_N)) g.push_back("force_N");
  if (ToJson(f.push.pulse_s) != ToJson(d.push.pulse_s)) g.push_back("pulse_s");
  if (f.push.magnitude_N) g.push_back("magnitude_N");
  if (f.push.impulse_Ns) g.push_back("impulse_Ns");
  if (f.push.direction_deg) g.push_back("direction_deg");
  if (f.push.elevation_deg) g.push_back("elevation_deg");
  if (f.push.impulse_envelope) g.push_back("impulse_envelope");
  if (f.push.profile != d.push.profile) g.push_back("profile");
  if (f.offset) g.push_back("offset");
  if (f.factor) g.push_back("factor");
  if (f.noise_std) g.push_back("std");
  if (f.delay_s) g.push_back("delay_s");
  if (f.period_s) g.push_back("period_s");
  if (f.duty) g.push_back("duty");
  return g;
}

bool Has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

}  // namespace

const fault::Push& FaultSpec::push() const {
  const fault::Push* p = std::get_if<fault::Push>(&params);
  GP_CHECK(p, "fault on " << channel << " is not a push");
  return *p;
}

fault::Push& FaultSpec::push() { return const_cast<fault::Push&>(static_cast<const FaultSpec&>(*this).push()); }

const char* FaultSpec::TypeName() const {
  return std::visit(Overloaded{[](const fault::Push&) { return "push"; },
                               [](const fault::Off& o) { return o.dropout ? "dropout" : "off"; },
                               [](const fault::Stuck&) { return "stuck"; }, [](const fault::Bias&) { return "bias"; },
                               [](const fault::Scale&) { return "scale"; }, [](const fault::Noise&) { return "noise"; },
                               [](const fault::Delay&) { return "delay"; },
                               [](const fault::Intermittent&) { return "intermittent"; },
                               [](const fault::NonFinite&) { return "non_finite"; }},
                    params);
}

fault::Written FaultSpec::ToWritten() const {
  WrittenFault w;
  w.channel = channel;
  w.type = TypeName();
  w.trigger = trigger;
  w.probability = probability;
  std::visit(Overloaded{[&](const fault::Push& p) { w.push = p; }, [&](const fault::Bias& b) { w.offset = b.offset; },
                        [&](const fault::Scale& s) { w.factor = s.factor; },
                        [&](const fault::Noise& n) { w.noise_std = n.std; },
                        [&](const fault::Delay& d) { w.delay_s = d.delay_s; },
                        [&](const fault::Intermittent& i) {
                          w.period_s = i.period_s;
                          w.duty = i.duty;
                        },
                        [](const auto&) {}},
             params);
  return w;
}

void FaultSpec::FromWritten(const fault::Written& w) {
  channel = w.channel;
  trigger = w.trigger;
  probability = w.probability;
  stray_keys.clear();
  missing_keys.clear();
  for (const FaultType& t : FaultTypes()) {
    if (w.type != t.name) continue;
    params = t.make(w);
    const std::vector<std::string> given = GivenParameters(w);
    for (const auto& g : given)
      if (!Has(t.allowed, g)) stray_keys.push_back(g);
    for (const auto& r : t.required)
      if (!Has(given, r)) missing_keys.push_back(r);
    return;
  }
  GP_CHECK(false, "unknown fault type " << w.type);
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
    // The base is a robot spec: a map of its keys. Any other file (text, empty, a list) would
    // leave the override alone and every other key silently at its default.
    ExpectNonEmptyMap(base, file, "the file it names (" + path + ") is not a robot spec: expected a map of the robot spec's keys");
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
  if (n.IsMap())  // `robot: {}` names no spec: every key would silently take its default
    ExpectNonEmptyMap(n, n, "expected a robot spec file, a map of the robot spec's keys or {file: ..., override: ...}, got an empty map");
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
// An envelope-relative push's impulse

void EnvelopeImpulse::Load(const ConfigNode& n) {
  if (!n.IsMap()) n.Fail("expected {file: PATH of an envelope.json, k: DISTRIBUTION, phase: DISTRIBUTION}");
  n.ExpectMapWithKeys({"file", "grid", "k", "phase"});
  const bool has_file = n.node()["file"].IsDefined(), has_grid = n.node()["grid"].IsDefined();
  if (has_file == has_grid)
    n.Fail("expected exactly one of 'file' (an envelope.json written by `gaitproof envelope`) or 'grid' (its cells, as a resolved campaign holds them)");
  if (!n.node()["k"].IsDefined()) n.Fail("expected 'k', the multiple of the envelope's boundary (a distribution)");
  if (has_file) {
    const ConfigNode file = n.Child("file");
    if (!file.IsScalar()) file.Fail("expected the path of an envelope.json");
    const std::string path = ResolveRelative(n.file(), file.AsString());
    if (!std::filesystem::is_regular_file(path)) file.Fail("'" + path + "' is not a readable file (expected an envelope.json)");
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) file.Fail("cannot read '" + path + "'");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::exception& e) {
      file.Fail("'" + path + "' is not JSON (" + e.what() + ")");
    }
    try {
      grid = EnvelopeGrid::FromEnvelopeJson(j, path);
    } catch (const InputError& e) {
      file.Fail(std::string("in the file it names: ") + e.what());
    }
  } else {
    LoadValue(n.Child("grid"), grid, Range::Any());
  }
  LoadValue(n.Child("k"), k, Range::Any());
  phase.reset();
  if (n.node()["phase"].IsDefined()) {
    Distribution p;
    LoadValue(n.Child("phase"), p, Range::Any());
    phase = p;
  }
}

nlohmann::json EnvelopeImpulse::ToJson() const {
  return {{"grid", grid.ToJson()}, {"k", k.ToJson()}, {"phase", Phase().ToJson()}};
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
  if (const std::string why = PathComponentProblem(c.name); !why.empty()) Fail(origin, "name", why);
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
