// The fault catalogue in campaigns: validation before the run, evidence per episode, coverage,
// plant channels through Plant::AddChannelFault, deliberately diverging episodes.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/fault_signal.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/faults.h"
#include "engine/plants.h"
#include "engine/runner.h"
#include "plants/lipm/lipm_plant.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;
using gaitproof::testing::WriteCampaign;

namespace {

const char* kBase =
    "name: faults\nplant: lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\nduration_s: 4.0\nepisodes: 4\nseed: 5\n";

std::string Root() { return GAITPROOF_SOURCE_DIR; }

/// A test plant: the LIPM with one extra channel, sensor.com_x (the x of the COM estimate in
/// {A}), whose faults go through FaultSignal, and which takes only bias and stuck.
class SensorLipm : public Plant {
 public:
  explicit SensorLipm(const Campaign& c) : inner_(MakeLipmPlant(c.robot.spec, c.lipm)) {}
  std::string Name() const override { return "sensor_lipm"; }
  std::vector<std::string> FaultChannels() const override { return {"push.com", "sensor.com_x"}; }
  void Reset(const InitialState& s, const RandomStream& rng) override {
    inner_->Reset(s, rng);
    signals_.clear();  // faults are per-episode
    rng_ = rng;
  }
  Feedback GetFeedback() override {
    Feedback fb = inner_->GetFeedback();
    for (auto& s : signals_) {
      double x = fb.com_A.x();
      s.Apply(fb.t_s, &x);
      fb.com_A.x() = x;
    }
    return fb;
  }
  void AddPush(const Push& p) override { inner_->AddPush(p); }
  void AddChannelFault(const ChannelFault& f) override {
    if (f.channel != "sensor.com_x" || (f.type != "bias" && f.type != "stuck"))
      throw InputError("plant 'sensor_lipm' has no fault channel '" + f.channel + "' accepting type '" + f.type + "'");
    signals_.emplace_back(f, 1, signals_.size(), rng_.Derive("sensor"));
  }
  std::vector<FaultEvidence> Evidence() const override {
    std::vector<FaultEvidence> e;
    for (const auto& s : signals_) e.push_back(s.evidence());
    return e;
  }
  void Advance(const StepCommand& c, double dt) override { inner_->Advance(c, dt); }
  const Truth& GetTruth() const override { return inner_->GetTruth(); }

 private:
  std::unique_ptr<Plant> inner_;
  std::vector<FaultSignal> signals_;
  RandomStream rng_;
};

void RegisterSensorLipm() {
  RegisterPlant("sensor_lipm", [](const Campaign& c) { return std::make_unique<SensorLipm>(c); });
}

/// Fault i's evidence as the store keeps it (store/record_codec.h).
nlohmann::json Evidence(const EpisodeResult& r, std::size_t i) { return ParamsToJson(r.params)["faults"][i]; }

}  // namespace

TEST_CASE("A fault on an undeclared channel, or of a type its channel cannot take, is refused before the run") {
  RegisterSensorLipm();
  const auto dir = ScratchDir("fault_refusals");
  auto expect_error = [&](const std::string& body, const std::string& key, const std::string& what) {
    const std::string path = WriteCampaign(dir, "c.yaml", body);
    INFO(body);
    CHECK_THROWS_WITH(LoadCampaign(path), Catch::Contains(path) && Catch::Contains(key) && Catch::Contains(what));
  };
  const std::string b = kBase;
  expect_error(b + "faults:\n  - {channel: imu.gyro, type: bias, offset: 0.1, trigger: {at_s: 1}}\n",
               "faults[0].channel", "no fault channel 'imu.gyro'");
  expect_error(b + "faults:\n  - {channel: feedback.imu, type: noise, std: 0.1, trigger: {at_s: 1}}\n",
               "faults[0].channel", "feedback.com");  // the message lists what exists
  expect_error(b + "faults:\n  - {channel: feedback.com, trigger: {at_s: 1}}\n", "faults[0].type",
               "type 'push' applies to push.* channels");
  expect_error(b + "faults:\n  - {channel: push.com, type: bias, offset: 1, trigger: {at_s: 1}}\n",
               "faults[0].type", "takes only type 'push'");
  expect_error(b + "faults:\n  - {channel: feedback.com, type: wobble, trigger: {at_s: 1}}\n",
               "faults[0].type", "expected one of");
  expect_error(b + "faults:\n  - {channel: feedback.com, type: bias, trigger: {at_s: 1}}\n", "faults[0]",
               "needs 'offset'");
  expect_error(b + "faults:\n  - {channel: feedback.com, type: bias, offset: [1, 2], trigger: {at_s: 1}}\n",
               "faults[0].offset", "list of 4");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: bias, offset: 0.01, std: 0.1, trigger: {at_s: 1}}\n",
               "faults[0].std", "takes no 'std'");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: off, trigger: {every: step}}\n",
               "faults[0].trigger.every", "applies to pushes");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: delay, delay_s: -1, trigger: {at_s: 1}}\n",
               "faults[0].delay_s", ">= 0");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: intermittent, period_s: 0.1, duty: 2, trigger: {at_s: 1}}\n",
               "faults[0].duty", "[0, 1]");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: off, trigger: {phase: [0.5, 0.2]}}\n",
               "faults[0].trigger.phase", "lo < hi");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: off, trigger: {support: both}}\n",
               "faults[0].trigger.support", "expected one of");
  expect_error(b + "faults:\n  - {channel: push.com, trigger: {step: 2, at_s: 1}}\n", "faults[0].trigger",
               "exactly one of");
  expect_error(b + "faults:\n  - {channel: push.com, magnitude_N: 5, trigger: {at_s: 1}}\n", "faults[0]",
               "need direction_deg");
  expect_error(b + "faults:\n  - {channel: push.com, magnitude_N: 5, direction_deg: 0, force_N: {x: 1}, trigger: {at_s: 1}}\n",
               "faults[0].force_N", "not both");
  expect_error(b + "faults:\n  - {channel: command.zmp, type: off, probability: 1.5, trigger: {at_s: 1}}\n",
               "faults[0].probability", "expected");
  // A plant channel: a type the plant does not take is refused by probing the plant.
  const std::string s = "name: faults\nplant: sensor_lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\nduration_s: 4.0\n";
  expect_error(s + "faults:\n  - {channel: sensor.com_x, type: noise, std: 0.01, trigger: {at_s: 1}}\n",
               "faults[0].type", "accepting type 'noise'");
  expect_error(s + "faults:\n  - {channel: sensor.com_x, type: bias, offset: 0.01, trigger: {step: 2}}\n",
               "faults[0].trigger", "takes a time window");
  CHECK_NOTHROW(LoadCampaign(WriteCampaign(dir, "ok.yaml", s + "faults:\n  - {channel: sensor.com_x, type: bias, offset: 0.01, trigger: {at_s: 1}}\n")));
}

TEST_CASE("Campaigns without the new fault keys keep their resolved form and hash") {
  const Campaign c = LoadCampaign(Root() + "/campaigns/smoke_lipm.yaml");
  const nlohmann::json f = ResolvedJson(c)["faults"][0];
  CHECK_FALSE(f.contains("type"));
  CHECK_FALSE(f.contains("probability"));
  CHECK_FALSE(f["trigger"].contains("support"));
  CHECK_FALSE(ResolvedJson(c).contains("episode_timeout_s"));
  const Campaign cat = LoadCampaign(Root() + "/campaigns/faults_catalogue_lipm.yaml");
  const Campaign back = LoadResolvedCampaign(ResolvedJson(cat), "resolved");
  CHECK(ConfigHash(back) == ConfigHash(cat));
  CHECK(ResolvedJson(cat)["faults"][1]["type"] == "scale");
}

TEST_CASE("Each fault of the catalogue campaign takes effect and records when and how much") {
  const Campaign c = LoadCampaign(Root() + "/campaigns/faults_catalogue_lipm.yaml");
  EpisodeRunner runner(c);
  const EpisodeResult r = runner.Run(0);
  REQUIRE(r.params.faults.size() == c.faults.size());
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const auto& e = Evidence(r, i);
    INFO("faults[" << i << "] " << e.dump());
    CHECK(e["fault"] == i);
    CHECK(e["channel"] == c.faults[i].channel);
    if (!e["present"].get<bool>()) continue;
    REQUIRE(e["t_active_s"].is_number());
    CHECK(e["max_abs_effect"].get<double>() > 0.0);
  }
  // The documented activation times.
  CHECK(Evidence(r, 0)["t_active_s"].get<double>() == Approx(1.0));
  CHECK(Evidence(r, 0)["max_abs_effect"].get<double>() == Approx(0.005));
  CHECK(Evidence(r, 3)["t_open_s"].get<double>() == Approx(2.4));
  CHECK(Evidence(r, 4)["t_open_s"].get<double>() == Approx(3.304));  // the first tick at or after 3.3
  CHECK(Evidence(r, 7)["max_abs_effect"].get<double>() == Approx(0.005));
  // The half-sine push: impulse within its range, at a quarter of step 4.
  bool found = false;
  for (const PushRecord& p : r.params.pushes) {
    found = true;
    CHECK(p.profile == std::optional<std::string>("half_sine"));
    CHECK(p.step == 4);
    CHECK(p.phase == Approx(0.25).margin(0.011));
    CHECK(p.impulse_Ns >= 0.2);
    CHECK(p.impulse_Ns <= 0.4);
  }
  CHECK(found);
  // The same episode without faults differs: the faults act on the loop.
  Campaign clean = c;
  clean.faults.clear();
  EpisodeRunner plain(clean);
  CHECK(ResultToJson(plain.Run(0)).dump() != ResultToJson(r).dump());
  // Per-episode data: running another episode in between changes nothing.
  (void)runner.Run(3);
  CHECK(ResultToJson(runner.Run(0)) == ResultToJson(r));
}

TEST_CASE("Every fault type changes the loop: each alone moves the episode off its fault-free run") {
  const auto dir = ScratchDir("fault_types_alone");
  const std::string clean_body =
      "name: alone\nplant: lipm\ngait:\n  - {until_s: 4.0, vx_mps: 0.0625}\nduration_s: 4.0\nepisodes: 1\nseed: 5\n";
  const std::vector<std::string> faults = {
      "{channel: feedback.com, type: off, trigger: {from_s: 1.0, until_s: 1.05}}",
      "{channel: feedback.com, type: dropout, trigger: {from_s: 1.0, until_s: 1.05}}",
      "{channel: feedback.com, type: stuck, trigger: {from_s: 1.0, until_s: 1.1}}",
      "{channel: feedback.com, type: bias, offset: 0.003, trigger: {from_s: 1.0}}",
      "{channel: feedback.com, type: scale, factor: 1.05, trigger: {from_s: 1.0}}",
      "{channel: feedback.com, type: noise, std: 0.001, trigger: {from_s: 1.0}}",
      "{channel: feedback.com, type: delay, delay_s: {uniform: [0.01, 0.02]}, trigger: {from_s: 1.0}}",
      "{channel: feedback.com, type: intermittent, period_s: 0.05, duty: 0.5, trigger: {from_s: 1.0}}",
      "{channel: command.zmp, type: bias, offset: [0.002, -0.002], trigger: {support: right}}",
      "{channel: command.step, type: scale, factor: [1.1, 1.0, 1.0], trigger: {phase: [0.5, 1.0]}}",
      "{channel: push.com, magnitude_N: 20, direction_deg: 90, pulse_s: 0.02, trigger: {at_s: 1.0}}",
  };
  std::string clean_export;
  {
    const Campaign c = LoadCampaign(WriteCampaign(dir, "clean.yaml", clean_body));
    clean_export = ResultToJson(EpisodeRunner(c).Run(0)).dump();
  }
  int n = 0;
  for (const auto& f : faults) {
    INFO(f);
    const Campaign c = LoadCampaign(WriteCampaign(dir, "f" + std::to_string(n++) + ".yaml",
                                                  clean_body + "faults:\n  - " + f + "\n"));
    const EpisodeResult r = EpisodeRunner(c).Run(0);
    const auto& e = Evidence(r, 0);
    INFO(e.dump());
    REQUIRE(e["t_active_s"].is_number());
    CHECK(e["max_abs_effect"].get<double>() > 0.0);
    // The COM path differs from the clean run: the fault reached the robot.
    nlohmann::json a = ResultToJson(r), b = nlohmann::json::parse(clean_export);
    CHECK(a["figures"]["com_displacement_W_m"] != b["figures"]["com_displacement_W_m"]);
  }
}

TEST_CASE("Plant channels: faults go through Plant::AddChannelFault and come back as evidence, per episode") {
  RegisterSensorLipm();
  const auto dir = ScratchDir("plant_channel");
  const Campaign c = LoadCampaign(WriteCampaign(dir, "c.yaml",
      "name: pc\nplant: sensor_lipm\ngait:\n  - {until_s: 3.0, vx_mps: 0.0625}\nduration_s: 3.0\nepisodes: 3\nseed: 2\n"
      "faults:\n  - {channel: sensor.com_x, type: bias, offset: {uniform: [0.002, 0.004]}, trigger: {from_s: 1.0, until_s: 2.0}}\n"
      "  - {channel: sensor.com_x, type: stuck, trigger: {at_s: 2.5, until_s: 2.6}}\n"));
  EpisodeRunner runner(c);
  const EpisodeResult r0 = runner.Run(0);
  const EpisodeResult r1 = runner.Run(1);
  const auto& b0 = Evidence(r0, 0);
  INFO(b0.dump());
  REQUIRE(b0["t_active_s"].is_number());
  CHECK(b0["t_active_s"].get<double>() == Approx(1.0));
  CHECK(b0["t_open_s"].get<double>() == Approx(1.0));
  CHECK(b0["max_abs_effect"].get<double>() == Approx(b0["value"][0].get<double>()));
  CHECK(b0["value"][0].get<double>() >= 0.002);
  CHECK(Evidence(r0, 1)["t_active_s"].is_number());
  CHECK(Evidence(r1, 0)["value"] != b0["value"]);  // drawn per episode
  CHECK(ResultToJson(runner.Run(0)) == ResultToJson(r0));  // nothing leaked from episode 1
}

TEST_CASE("A deliberately diverging episode is a solver_failure, the others complete") {
  const Campaign c = LoadCampaign(Root() + "/campaigns/faults_diverging_lipm.yaml");
  const auto dir = ScratchDir("diverging");
  RunOptions o;
  o.db_path = (dir / "r.db").string();
  o.threads = 2;
  o.progress = false;
  const RunSummary s = RunCampaign(c, o);
  CHECK(s.complete);
  CHECK(s.episodes == c.episodes);
  int failed = 0, ok = 0;
  ResultStore::Open(o.db_path, true)->ForEach([&](const EpisodeResult& r) {
    const bool present = r.params.faults.at(0).present;
    INFO(r.index << " " << StatusName(r.status));
    if (present) {
      ++failed;
      CHECK(r.status == EpisodeStatus::kSolverFailure);
      CHECK(r.sim_time_s < 1.3);
      CHECK(r.figures.error);
    } else {
      ++ok;
      CHECK(r.status == EpisodeStatus::kOk);
      CHECK(r.sim_time_s == Approx(3.0));
    }
  });
  CHECK(failed >= 1);
  CHECK(ok >= 1);
  CHECK(s.failures == failed);
}

TEST_CASE("A fault that never takes effect is listed as ineffective in the coverage") {
  const auto dir = ScratchDir("ineffective");
  // The LIPM's support exchange is instantaneous: a double-support fault never acts.
  const Campaign c = LoadCampaign(WriteCampaign(dir, "c.yaml", std::string(kBase) +
      "faults:\n  - {channel: command.zmp, type: bias, offset: 0.001, trigger: {from_s: 1.0}}\n"
      "  - {channel: feedback.com, type: bias, offset: 0.01, trigger: {support: double}}\n"
      "  - {channel: command.step, type: bias, offset: 0.0, trigger: {from_s: 1.0}}\n"));
  RunOptions o;
  o.db_path = (dir / "r.db").string();
  o.threads = 1;
  o.progress = false;
  const RunSummary s = RunCampaign(c, o);
  INFO(s.fault_coverage.dump());
  REQUIRE(s.fault_coverage["ineffective"].size() == 2);
  CHECK(s.fault_coverage["ineffective"][0] == "faults[1]: feedback.com bias");
  CHECK(s.fault_coverage["ineffective"][1] == "faults[2]: command.step bias");
  CHECK(s.fault_coverage["faults"][0]["episodes_effective"] == 4);
  auto store = ResultStore::Open(o.db_path, true);
  REQUIRE(store->GetInfo("fault_coverage"));
  CHECK(*store->GetInfo("fault_coverage") == s.fault_coverage);
}

TEST_CASE("An episode over its wall-clock budget is a timeout, the campaign goes on") {
  const auto dir = ScratchDir("timeout");
  const Campaign c = LoadCampaign(WriteCampaign(dir, "c.yaml", std::string(kBase) + "episode_timeout_s: 1.0e-9\n"));
  RunOptions o;
  o.db_path = (dir / "a.db").string();
  o.threads = 2;
  o.progress = false;
  const RunSummary s = RunCampaign(c, o);
  CHECK(s.complete);
  CHECK(s.timeouts == c.episodes);
  CHECK(s.failures == c.episodes);
  std::string first;
  ResultStore::Open(o.db_path, true)->ForEach([&](const EpisodeResult& r) {
    CHECK(r.status == EpisodeStatus::kTimeout);
    CHECK(r.verdicts.empty());
    if (first.empty()) first = ResultToJson(r).dump();
  });
  // A timeout row keeps nothing of the partial run: the same whenever it happens.
  EpisodeRunner runner(c);
  CHECK(ResultToJson(runner.Run(0)).dump() == first);
  // A generous budget changes nothing but the config.
  const Campaign roomy = LoadCampaign(WriteCampaign(dir, "d.yaml", std::string(kBase) + "episode_timeout_s: 600\n"));
  Campaign none = roomy;
  none.episode_timeout_s = 0.0;
  CHECK(ResultToJson(EpisodeRunner(roomy).Run(1)) == ResultToJson(EpisodeRunner(none).Run(1)));
}
