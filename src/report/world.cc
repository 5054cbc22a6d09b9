#include "report/world.h"

#include <set>

#include "core/config.h"
#include "report/analysis.h"

namespace gaitproof {

namespace {

constexpr KeyClass W = KeyClass::kWorld;
constexpr KeyClass S = KeyClass::kSystemUnderTest;
constexpr KeyClass R = KeyClass::kRun;

// The one table. docs/nightly.md §4 lists the same rows with the same reasons; the test
// tests/report/world_test.cc checks that every key of every shipped campaign is covered.
const std::vector<KeyRule> kTable = {
    // Bookkeeping of a run.
    {"name", R, "the campaign's name: the series a run belongs to, not what it runs"},
    {"description", R, "prose"},
    {"episodes", R, "how many scenarios are drawn; runs of different sizes share their first episodes"},
    {"sweep", R, "a sweep is refused by compare and history before the protocol is read"},
    // The world: what the robot meets.
    {"plant", W, "which physics the robot is simulated in"},
    {"plant_options", W, "the plant's simulation options"},
    {"lipm", W, "the LIPM plant's simulation options (its option section)"},
    {"gait", W, "the gait command schedule: what the operator asks the robot to do"},
    {"duration_s", W, "how long each scenario lasts"},
    {"seed", W, "which scenarios are drawn (a fresh seed is a fresh sample of the same protocol; history sets it aside)"},
    {"faults", W, "the fault distributions: what the world does to the robot"},
    {"requirements", W, "the judge: requirement ids, monitors and their parameters"},
    {"robot.mass_kg", W, "a physical property of the robot"},
    {"robot.com_height_m", W, "a physical property: the LIPM plant's pendulum length and the multibody robot's model height"},
    {"robot.gravity_mps2", W, "physics"},
    {"robot.foot", W, "the sole's geometry: hardware, and the support polygon the monitors judge against"},
    {"robot.gait", S, "the controller's nominal gait design (step time, step width, speed limits, pendulum constant); the LIPM plant starts its feet where this stance puts them, as a robot is started in the posture its software commands"},
    {"robot.limits", S, "the controller's clamps and limits"},
    {"robot.name", R, "a label"},
    {"controller", S, "the controller and its options"},
    // The multibody robot (plants/gtx3): hardware and physics are the world ...
    {"robot.multibody", W, "the multibody robot's hardware and physics unless a row below says otherwise"},
    {"robot.multibody.urdf", W, "the robot's links, masses and inertias"},
    {"robot.multibody.names", W, "which URDF links and joints are the feet, torso, IMU and legs"},
    {"robot.multibody.contact", W, "ground contact physics, and the plant's own contact truth the monitors read (foot_on_N, non_foot_threshold_N, zmp_valid_*): the judge's measurement, not the robot's software"},
    {"robot.multibody.integrator", W, "how the physics is integrated"},
    {"robot.multibody.imu", W, "the IMU hardware: rate, noise densities, biases and their walks"},
    {"robot.multibody.servo", W, "the servo hardware: torque, speed, friction, backlash, encoder, armature, gearing, rotor, and its bus latency (a property of the bus and the servo firmware's status return, which the robot software cannot set)"},
    // ... and the robot's software is the system under test.
    {"robot.multibody.servo.kp_Nm_per_rad", S, "the position gain the robot software writes to each servo"},
    {"robot.multibody.servo.kd_Nms_per_rad", S, "the damping gain the robot software writes to each servo"},
    {"robot.multibody.control_period_s", S, "the robot software's control tick"},
    {"robot.multibody.pattern", S, "the pattern generator and whole-body IK: posture, swing, COM correction, feedforward, heading hold, touchdown"},
    {"robot.multibody.estimator", S, "the state estimator: attitude filter, Kalman filter, touchdown and fall detection, feedback mode"},
};

bool CoveredBy(const std::string& path, const std::string& rule) {
  return path == rule || (path.size() > rule.size() && path.compare(0, rule.size(), rule) == 0 && path[rule.size()] == '.');
}

std::string StripIndices(const std::string& path) {
  std::string out;
  bool in_index = false;
  for (char ch : path) {
    if (ch == '[') in_index = true;
    else if (ch == ']') in_index = false;
    else if (!in_index) out += ch;
  }
  return out;
}

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// Copies into `out` the keys of `in` whose class is (keep_sut ? SUT : not SUT).
nlohmann::json Filter(const nlohmann::json& in, const std::string& path, bool keep_sut) {
  nlohmann::json out = nlohmann::json::object();
  for (auto it = in.begin(); it != in.end(); ++it) {
    const std::string sub = Join(path, it.key());
    const bool sut = ClassOfKey(sub) == KeyClass::kSystemUnderTest;
    bool deeper_rule = false;  // a row below this key classifies part of it otherwise
    for (const KeyRule& r : kTable)
      if (CoveredBy(r.path, sub) && r.path != sub && (r.cls == KeyClass::kSystemUnderTest) != sut)
        deeper_rule = true;
    if (it.value().is_object() && deeper_rule) {
      nlohmann::json child = Filter(it.value(), sub, keep_sut);
      if (!child.empty() || !keep_sut) out[it.key()] = std::move(child);
    } else if (sut == keep_sut) {
      out[it.key()] = it.value();
    }
  }
  return out;
}

void Leaves(const nlohmann::json& j, const std::string& path, std::vector<std::string>* out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) Leaves(it.value(), Join(path, it.key()), out);
  } else if (j.is_array() && !j.empty()) {
    for (const auto& e : j) Leaves(e, path, out);
  } else if (!path.empty()) {
    out->push_back(path);
  }
}

}  // namespace

const char* KeyClassName(KeyClass c) {
  switch (c) {
    case KeyClass::kWorld: return "world";
    case KeyClass::kSystemUnderTest: return "system under test";
    case KeyClass::kRun: return "run";
  }
  return "world";
}

const std::vector<KeyRule>& KeyTable() { return kTable; }

std::optional<KeyClass> ClassOfKey(const std::string& dotted) {
  const std::string path = StripIndices(dotted);
  const KeyRule* best = nullptr;
  std::size_t best_len = 0;
  for (const KeyRule& r : kTable) {
    const std::string rule = r.path;
    if (CoveredBy(path, rule) && (best == nullptr || rule.size() > best_len)) {
      best = &r;
      best_len = rule.size();
    }
  }
  if (best == nullptr) return std::nullopt;
  return best->cls;
}

nlohmann::json WorldOf(const nlohmann::json& protocol) {
  if (!protocol.is_object()) return protocol;
  return Filter(protocol, "", false);
}

nlohmann::json SystemUnderTestOf(const nlohmann::json& protocol) {
  if (!protocol.is_object()) return nlohmann::json::object();
  return Filter(protocol, "", true);
}

std::string WorldHash(const nlohmann::json& protocol) { return ProtocolHash(WorldOf(protocol)); }

std::vector<std::string> UnclassifiedKeys(const nlohmann::json& config) {
  std::vector<std::string> leaves, out;
  Leaves(config, "", &leaves);
  std::set<std::string> seen;
  for (const auto& l : leaves)
    if (!ClassOfKey(l) && seen.insert(l).second) out.push_back(l);
  return out;
}

std::vector<std::string> SystemUnderTestChanges(const nlohmann::json& protocol_a, const nlohmann::json& protocol_b,
                                                std::size_t limit) {
  return DiffJson(SystemUnderTestOf(protocol_a), SystemUnderTestOf(protocol_b), limit);
}

}  // namespace gaitproof
