// Episodes in worker processes (engine/isolation.h): the rows of an isolated run are those of
// an in-process run; a crash or a hang in one episode is that episode's row and the campaign
// goes on; a stop ends a hung episode within the grace.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <thread>

#include "store/record_codec.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/isolation.h"
#include "engine/plants.h"
#include "engine/pool.h"
#include "engine/runner.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;
using gaitproof::testing::WriteCampaign;

namespace {

enum class Misbehaviour { kAbort, kHang };

/// The LIPM, except in episode 7: aborts at its start, or never returns from a step.
class MisbehavingPlant : public Plant {
 public:
  MisbehavingPlant(std::unique_ptr<Plant> inner, Misbehaviour m) : inner_(std::move(inner)), m_(m) {}
  std::string Name() const override { return inner_->Name(); }
  std::vector<std::string> FaultChannels() const override { return inner_->FaultChannels(); }
  void Reset(const InitialState& initial, const RandomStream& rng) override {
    bad_ = rng.episode() == 7;
    if (bad_ && m_ == Misbehaviour::kAbort) std::abort();
    inner_->Reset(initial, rng);
  }
  Feedback GetFeedback() override { return inner_->GetFeedback(); }
  void AddPush(const Push& push) override { inner_->AddPush(push); }
  void AddChannelFault(const ChannelFault& f) override { inner_->AddChannelFault(f); }
  std::vector<FaultEvidence> Evidence() const override { return inner_->Evidence(); }
  void Advance(const StepCommand& command, double dt_s) override {
    if (bad_ && m_ == Misbehaviour::kHang)
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    inner_->Advance(command, dt_s);
  }
  const Truth& GetTruth() const override { return inner_->GetTruth(); }
  PlantCounters Counters() const override { return inner_->Counters(); }

 private:
  std::unique_ptr<Plant> inner_;
  Misbehaviour m_;
  bool bad_{false};
};

void RegisterMisbehavingPlants() {
  for (auto [name, m] : {std::pair{"test_abort_at_7", Misbehaviour::kAbort},
                         std::pair{"test_hang_at_7", Misbehaviour::kHang}}) {
    const Misbehaviour mode = m;
    RegisterPlant(name, [mode](const Campaign& c) -> std::unique_ptr<Plant> {
      Campaign lipm = c;
      lipm.plant = "lipm";
      return std::make_unique<MisbehavingPlant>(MakePlant(lipm), mode);
    });
  }
}

const char* kBody = R"(name: isolation
plant: %PLANT%
controller: {kind: capture_step, period_s: 0.008}
gait:
  - {until_s: 4.0, vx_mps: 0.0625}
duration_s: 4.0
episodes: 20
seed: 7
episode_timeout_s: 1.0
faults:
  - channel: push.com
    trigger: {every: gait_cycle, from_s: 1.6}
    force_N: {x: {uniform: [-10, 10]}, y: {uniform: [-10, 10]}, z: {uniform: [-10, 10]}}
    pulse_s: 0.05
)";

Campaign CampaignOn(const std::filesystem::path& dir, const std::string& plant) {
  std::string body = kBody;
  body.replace(body.find("%PLANT%"), 7, plant);
  return LoadCampaign(WriteCampaign(dir, plant + ".yaml", body));
}

RunOptions Options(const std::filesystem::path& dir, const std::string& name, bool isolate, int threads) {
  RunOptions o;
  o.db_path = (dir / (name + ".db")).string();
  o.threads = threads;
  o.progress = false;
  o.isolate = isolate;
  return o;
}

}  // namespace

TEST_CASE("A result survives the worker's wire format (ResultToWire as CBOR) field by field, NaN and infinities included") {
  EpisodeResult r;
  r.index = 12;
  r.seed = 9007199254740991ULL;
  PushRecord p;
  p.t_s = 4.8;
  p.force_N = {1.0 / 3.0, -0.0, 1e-300};
  r.params.drawn = true;
  r.params.pushes = {p};
  r.fell = true;
  r.t_fall_s = 5.123456789012345;
  r.fall_reason = "tilt";
  r.status = EpisodeStatus::kOk;
  r.steps = 17;
  r.sim_time_s = 5.2;
  r.terminated_early = true;
  r.figures.measured = true;
  r.figures.mean_speed_mps = std::numeric_limits<double>::quiet_NaN();
  r.figures.heading_change_rad = 0.1;
  Verdict v;
  v.requirement_id = "ZMP-01";
  v.monitor = "zmp_in_support_polygon";
  v.passed = false;
  v.worst_margin = -std::numeric_limits<double>::infinity();
  v.t_worst_s = 1.5;
  v.first_violation_s = 0.25;
  v.violation_duration_s = 0.125;
  v.undefined_duration_s = 0.5;
  v.char_scale = 0.01;
  v.n_samples = 1234;
  v.reason = "why";
  r.verdicts = {v, Verdict{}};
  r.wall_time_s = 0.75;
  r.origin = EpisodeOrigin{"envelope", std::nullopt, {{"direction_deg", 90}}};
  r.scenario = {{"noise", 3}};

  const auto bytes = nlohmann::json::to_cbor(ResultToWire(r));
  const EpisodeResult b = ResultFromWire(nlohmann::json::from_cbor(bytes));
  CHECK(ResultToJson(b).dump() == ResultToJson(r).dump());  // dump: NaN != NaN as a value
  CHECK(std::isnan(b.figures.mean_speed_mps));
  CHECK(b.wall_time_s == r.wall_time_s);
  REQUIRE(b.verdicts.size() == 2);
  CHECK(b.verdicts[0].worst_margin == -std::numeric_limits<double>::infinity());
  CHECK(b.verdicts[1].worst_margin == std::numeric_limits<double>::infinity());
  CHECK(b.verdicts[0].first_violation_s == v.first_violation_s);
  CHECK(!b.verdicts[1].first_violation_s);
  CHECK(b.scenario == r.scenario);
  CHECK(b.origin == r.origin);
}

TEST_CASE("An isolated run stores the rows of an in-process run, with 1 and 2 workers") {
  const auto dir = ScratchDir("isolation_same");
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  const RunOptions plain = Options(dir, "plain", false, 2);
  const RunOptions one = Options(dir, "iso1", true, 1);
  const RunOptions two = Options(dir, "iso2", true, 2);
  RunCampaign(c, plain);
  const RunSummary s1 = RunCampaign(c, one);
  const RunSummary s2 = RunCampaign(c, two);
  CHECK(s1.episodes == c.episodes);
  CHECK(s2.crashes == 0);
  const std::string e = gaitproof::testing::ExportText(plain.db_path);
  CHECK(!e.empty());
  CHECK(gaitproof::testing::ExportText(one.db_path) == e);
  CHECK(gaitproof::testing::ExportText(two.db_path) == e);
}

TEST_CASE("Isolated: an episode that aborts is a crash row naming the signal, and the other 19 are the rows they always are") {
  RegisterMisbehavingPlants();
  const auto dir = ScratchDir("isolation_abort");
  const Campaign bad = CampaignOn(dir, "test_abort_at_7");
  const Campaign good = CampaignOn(dir, "lipm");
  const RunOptions o = Options(dir, "abort", true, 2);
  const RunSummary s = RunCampaign(bad, o);
  CHECK(s.complete);
  CHECK(s.episodes == 20);
  CHECK(s.crashes == 1);

  EpisodeRunner reference(good);
  auto store = ResultStore::Open(o.db_path, true);
  for (std::int64_t i = 0; i < 20; ++i) {
    const EpisodeResult r = store->Read(i);
    if (i == 7) {
      CHECK(r.status == EpisodeStatus::kCrash);
      CHECK(r.figures.error.value_or("").find("signal 6 (SIGABRT)") != std::string::npos);
      CHECK(r.verdicts.empty());
    } else {
      CHECK(r.status == EpisodeStatus::kOk);
      CHECK(ResultToJson(r) == ResultToJson(reference.Run(i)));
    }
  }
}

TEST_CASE("Isolated: an episode that never returns from a step is killed at the hard limit, recorded as a timeout, and the run goes on") {
  RegisterMisbehavingPlants();
  const auto dir = ScratchDir("isolation_hang");
  const Campaign bad = CampaignOn(dir, "test_hang_at_7");
  CHECK(HardTimeout(bad) == 2.0);  // episode_timeout_s 1 s + at least 1 s for the watchdog
  const RunOptions o = Options(dir, "hang", true, 2);
  const RunSummary s = RunCampaign(bad, o);
  CHECK(s.complete);
  CHECK(s.episodes == 20);
  CHECK(s.timeouts == 1);
  auto store = ResultStore::Open(o.db_path, true);
  const EpisodeResult r = store->Read(7);
  CHECK(r.status == EpisodeStatus::kTimeout);
  CHECK(r.figures.error.value_or("").find("hard limit") != std::string::npos);
  CHECK(store->Read(8).status == EpisodeStatus::kOk);
}

TEST_CASE("Isolated: a stop while an episode hangs ends the run within the grace, stores no row for it, and keeps the rows before it") {
  RegisterMisbehavingPlants();
  const auto dir = ScratchDir("isolation_stop");
  Campaign bad = CampaignOn(dir, "test_hang_at_7");
  bad.episode_timeout_s = 0.0;  // no hard limit: only the stop can end episode 7
  std::atomic<bool> stop{false};
  RunOptions o = Options(dir, "stop", true, 1);
  o.stop = &stop;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    stop.store(true);
  });
  const RunSummary s = RunCampaign(bad, o);
  stopper.join();
  CHECK(s.interrupted);
  CHECK(!s.complete);
  {
    auto store = ResultStore::Open(o.db_path, true);
    for (std::int64_t i : store->Indices()) CHECK(i < 7);
  }
  // The rows kept are those of an uninterrupted run (a resume continues from them).
  Campaign good = CampaignOn(dir, "lipm");
  good.episode_timeout_s = 0.0;
  RunOptions plain = Options(dir, "plain", false, 1);
  RunCampaign(good, plain);
  auto a = ResultStore::Open(o.db_path, true);
  auto b = ResultStore::Open(plain.db_path, true);
  for (std::int64_t i : a->Indices()) CHECK(ResultToJson(a->Read(i)) == ResultToJson(b->Read(i)));
}
