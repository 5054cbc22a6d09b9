#include "core/robot_spec.h"

#include <cmath>
#include <sstream>

#include "core/lipm.h"

namespace gaitproof {

void Interval::Load(const ConfigNode& n) {
  if (!n.IsSequence() || n.node().size() != 2) n.Fail("expected a list [lo, hi] of two numbers");
  lo = n.Element(0).AsDouble();
  hi = n.Element(1).AsDouble();
  if (!(lo <= hi)) n.Fail("expected lo <= hi in [lo, hi]");
}

ConfigNode PlantSections::Get(const std::string& key) const {
  const auto it = sections.find(key);
  if (it != sections.end()) return it->second;
  return ConfigNode(YAML::Node(YAML::NodeType::Undefined), "", key);
}

void RobotSpec::Load(const ConfigNode& n) {
  if (!n.IsMap()) n.Fail("expected a map of keys");
  YamlLoader loader(n);
  Visit(loader);
  plant_sections.sections.clear();
  for (const auto& kv : n.node()) {
    const std::string key = MapKey(n, kv.first);
    if (loader.Seen(key) || !kv.second.IsMap()) continue;
    plant_sections.sections.emplace(key, n.Child(key));
    loader.MarkSeen(key);
  }
  loader.CheckNoUnknownKeys();
}

nlohmann::json RobotSpec::ToJson() const {
  JsonWriter w;
  const_cast<RobotSpec*>(this)->Visit(w);
  nlohmann::json j = w.Take();
  for (const auto& [key, node] : plant_sections.sections) j[key] = YamlToJson(node.node());
  return j;
}

void RobotSpec::Validate(const std::string& origin) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(origin + ": key '" + key + "': " + what);
  };
  const GaitParameters g = DeriveGait(*this);
  if (!(g.alpha < gait.beta_m)) fail("gait.beta_m", "must exceed α (step time too short)");
  if (!(gait.delta_m > gait.beta_m)) fail("gait.delta_m", "expected δ > β");
  // The gait constants follow from C = sqrt(g / com_height_m) (or the given pendulum constant)
  // through cosh(C·T/2) and sinh(C·T/2), which overflow past C·T/2 ≈ 710: a COM height of
  // micrometres gives α = 0 and a nominal start that is not finite.
  if (!(std::isfinite(g.C) && g.C > 0.0 && std::isfinite(std::cosh(g.C * g.tau0)) && g.alpha > 0.0 &&
        std::isfinite(g.phi) && std::isfinite(g.vy_max))) {
    std::ostringstream os;
    os.precision(6);
    os << "gives a degenerate LIPM gait (C = " << g.C << " 1/s, C·step_time_s/2 = " << g.C * g.tau0
       << ", alpha = " << g.alpha << " m): expected a value for which cosh(C·step_time_s/2) is finite "
       << "(C·step_time_s/2 below 700), C = sqrt(gravity_mps2 / com_height_m)";
    fail(gait.pendulum_constant_radps > 0.0 ? "gait.pendulum_constant_radps" : "com_height_m", os.str());
  }
  if (!(limits.step_width_m.lo > 0.0)) fail("limits.step_width_m", "expected a positive minimum width");
  if (!(limits.step_time_s.lo > 0.0)) fail("limits.step_time_s", "expected a positive minimum step time");
  if (!(limits.step_time_s.lo <= gait.step_time_s && gait.step_time_s <= limits.step_time_s.hi))
    fail("gait.step_time_s", "must lie inside limits.step_time_s");
  if (!(limits.zmp_x_m.lo <= 0.0 && limits.zmp_x_m.hi >= 0.0)) fail("limits.zmp_x_m", "must contain 0");
  if (!(limits.zmp_y_m.lo <= 0.0 && limits.zmp_y_m.hi >= 0.0)) fail("limits.zmp_y_m", "must contain 0");
  if (limits.zmp_x_m.lo < foot.x_back() || limits.zmp_x_m.hi > foot.x_front())
    fail("limits.zmp_x_m", "must lie inside the foot sole");
  if (-limits.zmp_y_m.lo > 0.5 * foot.width_m || limits.zmp_y_m.hi > 0.5 * foot.width_m)
    fail("limits.zmp_y_m", "must lie inside the foot sole");
}

GaitParameters DeriveGait(const RobotSpec& spec) {
  GaitParameters g;
  g.C = spec.gait.pendulum_constant_radps > 0.0 ? spec.gait.pendulum_constant_radps
                                                : std::sqrt(spec.gravity_mps2 / spec.com_height_m);
  g.tau0 = 0.5 * spec.gait.step_time_s;
  g.beta = spec.gait.beta_m;
  g.delta = spec.gait.delta_m;
  g.alpha = g.beta / std::cosh(g.C * g.tau0);
  g.vx_max = spec.gait.vx_max_mps;
  g.phi = g.C * g.tau0 * g.vx_max / std::sinh(g.C * g.tau0);
  const double tau_delta = lipm::TimeFromApex(g.delta, g.alpha, g.C);
  g.vy_max = (g.delta - g.beta) / (tau_delta + g.tau0);
  g.vyaw_max = spec.gait.vyaw_max_radps;
  g.gamma = spec.limits.step_yaw_max_rad;
  return g;
}

RobotSpec LoadRobotSpec(const std::string& file) {
  RobotSpec spec = LoadYamlFile<RobotSpec>(file);
  spec.Validate(file);
  return spec;
}

}  // namespace gaitproof
