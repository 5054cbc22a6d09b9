// The system under test apart from the world (report/world.h): every class of key, the world
// hash, compare refusing a change of the world and naming a change of the system under test,
// and the committed baselines (resolved GTX-III and LIPM campaigns) classified key by key.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "report/baseline.h"
#include "report/compare.h"
#include "report/test_fixtures.h"
#include "report/world.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kEpisodes = 120;
bool BaseFalls(std::int64_t i) { return i % 40 >= 36; }
bool Never(std::int64_t) { return false; }

/// A synthetic GTX-III campaign carrying a `multibody:` section (hardware and software keys).
nlohmann::json MultibodyConfig() {
  nlohmann::json c = SyntheticConfig(kEpisodes, 9);
  c["plant"] = "gtx3";
  c["robot"]["multibody"] = {
      {"urdf", "plants/gtx3/gtx3.urdf"},
      {"control_period_s", 0.008},
      {"servo", {{"kp_Nm_per_rad", 30.9}, {"kd_Nms_per_rad", 1.1}, {"latency_s", 0.0085}, {"stall_torque_Nm", 6.0}}},
      {"imu", {{"rate_hz", 500.0}, {"gyro_noise_density_radps_per_sqrtHz", 8.7e-5}}},
      {"contact", {{"stiffness_Pa", 1.0e7}, {"foot_on_N", 0.5}}},
      {"integrator", {{"method", "semi_implicit"}, {"step_s", 0.001}}},
      {"pattern", {{"lift_height_m", 0.025}, {"com_correction_gain", 0.01}}},
      {"estimator", {{"preview_s", 0.02}, {"mahony_ki_radps2", 0.25}}}};
  return c;
}

std::string Db(const std::string& name, const nlohmann::json& config) {
  return BuildDb(FreshDir(name), kEpisodes, 9, BaseFalls, Never, config);
}

std::string RefusalOf(const std::string& base, const std::string& now) {
  try {
    Compare(LoadBaseline(base), AnalyzeDatabase(now), 0.05);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

nlohmann::json ReadJson(const std::string& file) {
  std::ifstream in(file);
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("world: each key of the table is classified as its row says") {
  CHECK(ClassOfKey("robot.mass_kg") == KeyClass::kWorld);
  CHECK(ClassOfKey("faults[0].force_N.x") == KeyClass::kWorld);
  CHECK(ClassOfKey("requirements[1].safety_margin_m") == KeyClass::kWorld);
  CHECK(ClassOfKey("seed") == KeyClass::kWorld);
  CHECK(ClassOfKey("robot.multibody.servo.latency_s") == KeyClass::kWorld);
  CHECK(ClassOfKey("robot.multibody.servo.stall_torque_Nm") == KeyClass::kWorld);
  CHECK(ClassOfKey("robot.multibody.imu.gyro_noise_density_radps_per_sqrtHz") == KeyClass::kWorld);
  CHECK(ClassOfKey("robot.multibody.contact.foot_on_N") == KeyClass::kWorld);
  CHECK(ClassOfKey("robot.multibody.servo.kp_Nm_per_rad") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("robot.multibody.servo.kd_Nms_per_rad") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("robot.multibody.pattern.lift_height_m") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("robot.multibody.estimator.preview_s") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("robot.gait.step_time_s") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("robot.limits.zmp_y_m") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("controller.period_s") == KeyClass::kSystemUnderTest);
  CHECK(ClassOfKey("episodes") == KeyClass::kRun);
  CHECK(ClassOfKey("description") == KeyClass::kRun);
  // A prefix that is not a whole key does not cover it.
  CHECK_FALSE(ClassOfKey("robot.massive"));
  CHECK_FALSE(ClassOfKey("a_key_from_the_future"));
}

TEST_CASE("world: the world hash moves with the world only") {
  const nlohmann::json base = ProtocolOf(MultibodyConfig());
  nlohmann::json sut = MultibodyConfig();
  sut["robot"]["multibody"]["servo"]["kp_Nm_per_rad"] = 27.0;
  sut["robot"]["multibody"]["pattern"]["lift_height_m"] = 0.02;
  nlohmann::json hw = MultibodyConfig();
  hw["robot"]["multibody"]["servo"]["latency_s"] = 0.0125;
  CHECK(ProtocolHash(ProtocolOf(sut)) != ProtocolHash(base));
  CHECK(WorldHash(ProtocolOf(sut)) == WorldHash(base));
  CHECK(WorldHash(ProtocolOf(hw)) != WorldHash(base));
  // The world keeps the servo's hardware beside the removed gains, and nothing of the software.
  const nlohmann::json w = WorldOf(base);
  CHECK(w["robot"]["multibody"]["servo"].contains("latency_s"));
  CHECK_FALSE(w["robot"]["multibody"]["servo"].contains("kp_Nm_per_rad"));
  CHECK_FALSE(w["robot"]["multibody"].contains("pattern"));
  CHECK_FALSE(w["robot"].contains("gait"));
  const nlohmann::json s = SystemUnderTestOf(base);
  CHECK(s["robot"]["multibody"]["servo"].size() == 2);
  CHECK(s["robot"]["multibody"]["estimator"]["preview_s"] == 0.02);
  CHECK_FALSE(s.contains("faults"));
}

TEST_CASE("world: compare compares a change of the robot software and names each changed key") {
  const std::string base = Db("world_sut_base", MultibodyConfig());
  nlohmann::json c = MultibodyConfig();
  c["robot"]["multibody"]["servo"]["kp_Nm_per_rad"] = 27.0;
  c["robot"]["multibody"]["estimator"]["preview_s"] = 0.03;
  c["robot"]["gait"]["step_time_s"] = 0.75;
  c["controller"]["period_s"] = 0.01;
  const std::string now = Db("world_sut_now", c);
  const Comparison cmp = Compare(LoadBaseline(base), AnalyzeDatabase(now), 0.05);
  const auto& k = cmp.changed_keys;
  CHECK(std::find(k.begin(), k.end(), "robot.multibody.servo.kp_Nm_per_rad") != k.end());
  CHECK(std::find(k.begin(), k.end(), "robot.multibody.estimator.preview_s") != k.end());
  CHECK(std::find(k.begin(), k.end(), "robot.gait.step_time_s") != k.end());
  CHECK(std::find(k.begin(), k.end(), "controller.period_s") != k.end());
  CHECK(k.size() == 4);
  CHECK(cmp.shared_episodes == kEpisodes);
  const std::string md = CompareMarkdown(cmp, 10);
  CHECK(md.find("robot.multibody.servo.kp_Nm_per_rad: 30.9 vs 27.0") != std::string::npos);
  // The run's bookkeeping is neither: another description is compared without a note.
  nlohmann::json d = MultibodyConfig();
  d["description"] = "another text";
  CHECK(Compare(LoadBaseline(base), AnalyzeDatabase(Db("world_run_now", d)), 0.05).changed_keys.empty());
}

TEST_CASE("world: compare refuses a change of the robot hardware, the physics or the faults by name") {
  const std::string base = Db("world_hw_base", MultibodyConfig());
  nlohmann::json lat = MultibodyConfig();
  lat["robot"]["multibody"]["servo"]["latency_s"] = 0.0125;
  std::string msg = RefusalOf(base, Db("world_hw_latency", lat));
  CHECK(msg.find("different protocols") != std::string::npos);
  CHECK(msg.find("robot.multibody.servo.latency_s: 0.0085 vs 0.0125") != std::string::npos);
  nlohmann::json imu = MultibodyConfig();
  imu["robot"]["multibody"]["imu"]["gyro_noise_density_radps_per_sqrtHz"] = 1.0e-4;
  CHECK(RefusalOf(base, Db("world_hw_imu", imu)).find("robot.multibody.imu.gyro_noise") != std::string::npos);
  nlohmann::json contact = MultibodyConfig();
  contact["robot"]["multibody"]["contact"]["foot_on_N"] = 1.0;
  CHECK(RefusalOf(base, Db("world_hw_contact", contact)).find("contact.foot_on_N") != std::string::npos);
  // A software key changed beside a hardware key: the refusal names only the world's key.
  nlohmann::json both = lat;
  both["robot"]["multibody"]["servo"]["kp_Nm_per_rad"] = 27.0;
  msg = RefusalOf(base, Db("world_hw_both", both));
  CHECK(msg.find("latency_s") != std::string::npos);
  CHECK(msg.find("kp_Nm_per_rad") == std::string::npos);
}

TEST_CASE("world: every key of the committed baselines is classified and their hashes still verify") {
  const fs::path dir = fs::path(GAITPROOF_SOURCE_DIR) / "reports" / "baselines";
  int seen = 0;
  for (const char* name : {"paper_gtx3.json", "paper_gtx3_open_loop.json", "paper_lipm.json",
                           "paper_lipm_open_loop.json", "smoke_lipm.json"}) {
    const std::string file = (dir / name).string();
    const nlohmann::json j = ReadJson(file);
    INFO(name);
    CHECK(UnclassifiedKeys(j["protocol"]).empty());
    CHECK(UnclassifiedKeys(nlohmann::json{{"controller", j["controller"]}, {"robot", {{"limits", j["robot_limits"]}}}}).empty());
    const RunSide side = LoadBaselineJson(file);  // the stored protocol_hash still verifies
    CHECK(side.protocol_hash == j["protocol_hash"].get<std::string>());
    CHECK(WorldHash(side.protocol).size() == 64);
    ++seen;
  }
  CHECK(seen == 5);
  // The GTX-III's resolved multibody section: hardware in the world, software outside it.
  const nlohmann::json g = ReadJson((dir / "paper_gtx3.json").string())["protocol"];
  const nlohmann::json w = WorldOf(g)["robot"]["multibody"];
  for (const char* hw : {"urdf", "names", "contact", "integrator", "imu"}) CHECK(w.contains(hw));
  for (const char* sw : {"pattern", "estimator", "control_period_s"}) CHECK_FALSE(w.contains(sw));
}
