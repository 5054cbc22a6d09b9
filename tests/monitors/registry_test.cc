// The monitor registry: spec/requirements/walking.yaml builds one monitor per requirement;
// unknown kinds are InputErrors; new requirement fields load with defaults and ranges.
#include <catch2/catch.hpp>

#include <string>

#include "core/config.h"
#include "core/robot_spec.h"
#include "monitors/fall.h"
#include "monitors/registry.h"
#include "truth_builders.h"

using namespace gaitproof;

namespace {
std::string Root() { return GAITPROOF_SOURCE_DIR; }
}  // namespace

TEST_CASE("walking.yaml builds its monitors, each verdict tied to its requirement id") {
  const RobotSpec spec = LoadRobotSpec(Root() + "/spec/robots/gtx3.yaml");
  const RequirementSet set = LoadRequirementSet(Root() + "/spec/requirements/walking.yaml");
  auto monitors = MakeMonitors(set, spec);
  REQUIRE(monitors.size() == set.requirements.size());
  const double dt = 0.008;
  for (int k = 0; k <= 100; ++k) {
    const Truth tr = test::NominalTruth(k * dt);
    for (auto& m : monitors) m->Observe(tr, StepCommand{}, dt);
  }
  for (std::size_t i = 0; i < monitors.size(); ++i) {
    const Verdict v = monitors[i]->GetVerdict();
    INFO(set.requirements[i].id << ": " << v.reason);
    CHECK(v.requirement_id == set.requirements[i].id);
    CHECK(v.monitor == set.requirements[i].monitor);
    CHECK(v.passed);  // one nominal step passes every walking requirement
    CHECK(v.n_samples == 101);
    CHECK_FALSE(monitors[i]->Terminal());
  }
  CHECK(monitors[0]->GetVerdict().worst_margin == Approx(0.035));  // ZMP-01: 0.040 − 0.005
}

TEST_CASE("Every registered kind is accepted by the requirement schema and builds") {
  const RobotSpec spec;
  const auto kinds = MonitorKinds();
  CHECK(kinds.size() == 4);
  for (const std::string& kind : kinds) {
    const std::string text = "requirements:\n  - {id: X-01, monitor: " + kind + "}\n";
    RequirementSet set;
    LoadValue(ParseYamlText(text, "req.yaml"), set, Range::Any());
    auto m = MakeMonitor(set.requirements[0], spec);
    REQUIRE(m != nullptr);
    CHECK(m->GetVerdict().monitor == kind);
  }
}

TEST_CASE("An unknown monitor kind is an InputError naming the requirement") {
  Requirement r;
  r.id = "BAD-01";
  r.monitor = "zmp_inside";
  CHECK_THROWS_AS(MakeMonitor(r, RobotSpec{}), InputError);
  CHECK_THROWS_WITH(MakeMonitor(r, RobotSpec{}), Catch::Contains("BAD-01") && Catch::Contains("zmp_inside"));
}

TEST_CASE("Requirement loading takes any kind and the registry refuses an unknown one, naming file and key") {
  const ConfigNode n = ParseYamlText("requirements:\n  - {id: A-01, monitor: fall}\n  - {id: B-01, monitor: falll}\n",
                                     "req.yaml");
  RequirementSet set;
  LoadValue(n, set, Range::Any());
  CHECK(set.requirements[1].monitor == "falll");
  CHECK_THROWS_WITH(CheckMonitorKinds(n), Catch::Contains("req.yaml:3") &&
                                              Catch::Contains("key 'requirements[1].monitor'") &&
                                              Catch::Contains("got 'falll'"));
  CHECK_NOTHROW(CheckMonitorKinds(ParseYamlText("requirements:\n  - {id: A-01, monitor: fall}\n", "req.yaml")));
}

TEST_CASE("Monitor parameters load from YAML with defaults and are range-checked") {
  auto load = [](const std::string& extra) {
    RequirementSet set;
    LoadValue(ParseYamlText("requirements:\n  - {id: F-01, monitor: fall" + extra + "}\n", "req.yaml"), set,
              Range::Any());
    return set.requirements.at(0);
  };
  const Requirement d = load("");
  CHECK(d.params.Get<FallParameters>().fall_tilt_max_rad == Approx(0.785398));
  CHECK(d.params.Get<FallParameters>().fall_com_height_fraction == Approx(0.6));
  CHECK(d.params.Get<FallParameters>().flight_time_max_s == Approx(0.05));
  CHECK(d.params.Get<FallParameters>().non_foot_contact_min_samples == 2);
  CHECK(d.params.Get<FallParameters>().non_foot_contact_min_duration_s == Approx(0.005));
  CHECK(d.params.Get<CaptureRegionParameters>().capture_steps == 8);
  const Requirement c = load(", fall_tilt_max_rad: 0.5, capture_steps: 3");
  CHECK(c.params.Get<FallParameters>().fall_tilt_max_rad == 0.5);
  CHECK(c.params.Get<CaptureRegionParameters>().capture_steps == 3);
  CHECK_THROWS_AS(load(", fall_com_height_fraction: 1.5"), InputError);
  CHECK_THROWS_AS(load(", capture_steps: -1"), InputError);
  CHECK_THROWS_AS(load(", flight_time_max_s: 0"), InputError);
}

TEST_CASE("Every requirement reads and writes the keys of every registered parameter struct once") {
  RequirementSet set;
  LoadValue(ParseYamlText("requirements:\n  - {id: Z-01, monitor: zmp_in_support_polygon, flight_time_max_s: 0.1}\n",
                          "req.yaml"),
            set, Range::Any());
  const Requirement& r = set.requirements.at(0);
  // A key of another kind's struct is taken, as it always was (each monitor reads its own).
  CHECK(r.params.Get<FallParameters>().flight_time_max_s == 0.1);
  std::vector<std::string> keys;
  const nlohmann::json written = ToJson(r);
  for (const auto& kv : written.items()) keys.push_back(kv.key());
  CHECK(keys == std::vector<std::string>{"capture_steps", "description", "fall_com_height_fraction",
                                         "fall_tilt_max_rad", "flight_time_max_s", "id",
                                         "max_failure_probability", "monitor", "non_foot_contact_min_duration_s",
                                         "non_foot_contact_min_samples", "safety_margin_m"});
  // A copy owns its parameters.
  Requirement copy = r;
  copy.params.Get<CaptureRegionParameters>().capture_steps = 2;
  CHECK(r.params.Get<CaptureRegionParameters>().capture_steps == 8);
  CHECK(ToJson(copy)["capture_steps"] == 2);
  CHECK_THROWS_WITH(LoadValue(ParseYamlText("requirements:\n  - {id: F-01, monitor: fall, capture_steps: 65}\n", "r.yaml"),
                              set, Range::Any()),
                    Catch::Contains("r.yaml:2") && Catch::Contains("capture_steps"));
}
