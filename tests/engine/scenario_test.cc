#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "store/record_codec.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/plants.h"
#include "engine/pool.h"
#include "engine/runner.h"
#include "engine/scenario.h"
#include "plants/lipm/lipm_plant.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;

namespace {

Campaign Shipped(const std::string& name) {
  return LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/" + name);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string RunAndExport(const Campaign& c, const std::string& db, int threads) {
  RunOptions o;
  o.db_path = db;
  o.threads = threads;
  o.progress = false;
  RunCampaign(c, o);
  return gaitproof::testing::ExportText(db);
}

/// The explicit request that replays a result from the scenario it recorded.
EpisodeRequest FromRow(const Campaign& c, const EpisodeResult& r) {
  EpisodeRequest q;
  q.index = r.index;
  q.scenario = ScenarioFromJson(r.scenario, "row");
  ValidateScenario(c, *q.scenario, "row");
  q.origin = OriginToJson(r.origin);
  return q;
}

}  // namespace

TEST_CASE("Exports of the shipped smoke and fault-catalogue campaigns equal those committed before the scenario seam") {
  const auto dir = ScratchDir("scenario_exports");
  const std::string data = std::string(GAITPROOF_SOURCE_DIR) + "/tests/engine/data/";
  CHECK(RunAndExport(Shipped("smoke_lipm.yaml"), (dir / "smoke.db").string(), 2) ==
        ReadFile(data + "smoke_lipm.export.jsonl"));
  Campaign cat = Shipped("faults_catalogue_lipm.yaml");
  cat.episodes = 8;
  CHECK(RunAndExport(cat, (dir / "cat.db").string(), 2) == ReadFile(data + "faults_catalogue_lipm.8.export.jsonl"));
}

TEST_CASE("A sampled episode and the explicit scenario read back from its row give identical rows") {
  const auto dir = ScratchDir("scenario_roundtrip");
  for (const char* name : {"smoke_lipm.yaml", "faults_catalogue_lipm.yaml"}) {
    Campaign c = Shipped(name);
    c.episodes = 6;
    const std::string db = (dir / (std::string(name) + ".db")).string();
    RunAndExport(c, db, 1);
    auto store = ResultStore::Open(db, true);
    EpisodeRunner runner(c);
    for (std::int64_t i = 0; i < c.episodes; ++i) {
      const EpisodeResult row = store->Read(i);
      REQUIRE(OriginToJson(row.origin) == SampledOrigin(i));
      REQUIRE(row.scenario.is_object());
      const EpisodeResult again = runner.Run(FromRow(c, row));
      INFO(name << " episode " << i);
      CHECK(ResultToJson(again).dump() == ResultToJson(row).dump());
      CHECK(again.scenario == row.scenario);
      CHECK(again.origin == row.origin);
    }
  }
}

TEST_CASE("Occurrence k of a gait-cycle push takes its own force and starts at the chosen phase") {
  const Campaign c = Shipped("smoke_lipm.yaml");  // pushes every gait cycle from 1.6 s (steps of 0.8 s)
  Scenario s;
  s.noise = {c.seed, 0};
  FaultDraw d;
  PushOccurrence quiet;
  quiet.values = {Vec3(0.0, 0.0, 0.0), 0.05, "rect"};
  d.pushes = {quiet, quiet};
  PushOccurrence third;
  third.values = {Vec3(0.0, 7.0, 0.0), 0.05, "rect"};
  third.start.kind = PushStart::Kind::kPhase;
  third.start.phase = 0.3;
  d.pushes.push_back(third);
  s.faults = {d};
  ValidateScenario(c, s, "test");

  EpisodeRequest q;
  q.scenario = s;
  Trace trace;
  EpisodeRunner runner(c);
  const EpisodeResult r = runner.Run(q, &trace);
  REQUIRE(r.status == EpisodeStatus::kOk);
  // The third firing of the trigger is the exchange at 1.6 + 2 * 1.6 = 4.8 s; phase 0.3 of the
  // 0.8 s nominal step puts the push at 5.04 s, for 0.05 s.
  const nlohmann::json pushes = ParamsToJson(r.params)["pushes"];
  REQUIRE(pushes.size() == 3);
  CHECK(pushes[2]["t_s"].get<double>() == Approx(5.04).margin(1e-9));
  CHECK(pushes[2]["phase"].get<double>() == Approx(0.3).margin(1e-6));
  CHECK(pushes[2]["force_N"][1].get<double>() == 7.0);
  const std::vector<double> t = trace.Values("t"), fy = trace.Values("push_y_N");
  int pushed = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool inside = t[k] >= 5.04 - 1e-9 && t[k] < 5.09 - 1e-9;
    CHECK(fy[k] == (inside ? 7.0 : 0.0));
    pushed += inside ? 1 : 0;
  }
  CHECK(pushed >= 6);  // 0.05 s at 8 ms ticks
  // The fourth firing finds no occurrence left: no further push.
  CHECK(r.scenario["faults"][0]["pushes"].size() == 3);
}

TEST_CASE("A push may start at an absolute time or at a phase of a given step, independent of the trigger") {
  const Campaign c = Shipped("smoke_lipm.yaml");
  Scenario s;
  s.noise = {c.seed, 0};
  FaultDraw d;
  PushOccurrence at;
  at.values = {Vec3(3.0, 0.0, 0.0), 0.05, "rect"};
  at.start.kind = PushStart::Kind::kAtTime;
  at.start.t_s = 0.5;
  PushOccurrence step;
  step.values = {Vec3(0.0, -2.0, 0.0), 0.05, "half_sine"};
  step.start.kind = PushStart::Kind::kStepPhase;
  step.start.step = 3;
  step.start.phase = 0.25;
  d.pushes = {at, step};
  s.faults = {d};
  ValidateScenario(c, s, "test");
  EpisodeRequest q;
  q.scenario = s;
  const EpisodeResult r = EpisodeRunner(c).Run(q);
  const nlohmann::json pushes = ParamsToJson(r.params)["pushes"];
  REQUIRE(pushes.size() == 2);  // the trigger's own firings find no occurrence of their own
  CHECK(pushes[0]["t_s"].get<double>() == Approx(0.5));
  CHECK(pushes[1]["step"].get<std::int64_t>() == 3);
  CHECK(pushes[1]["phase"].get<double>() == Approx(0.25).margin(1e-6));
  CHECK(pushes[1]["profile"] == "half_sine");
  // And the realised scenario replays it exactly.
  const EpisodeResult again = EpisodeRunner(c).Run(FromRow(c, r));
  CHECK(ResultToJson(again).dump() == ResultToJson(r).dump());
}

TEST_CASE("An invalid explicit scenario is refused with a message naming the field") {
  const Campaign c = Shipped("smoke_lipm.yaml");
  auto one_push = [&](Vec3 f, double duration, double phase) {
    Scenario s;
    FaultDraw d;
    PushOccurrence o;
    o.values = {f, duration, "rect"};
    if (phase >= 0) {
      o.start.kind = PushStart::Kind::kPhase;
      o.start.phase = phase;
    }
    d.pushes = {o};
    s.faults = {d};
    return s;
  };
  CHECK_NOTHROW(ValidateScenario(c, one_push(Vec3(10.0, -10.0, 0.0), 0.05, 0.0), "t"));
  CHECK_THROWS_WITH(ValidateScenario(c, one_push(Vec3(1.0, 0.0, 0.0), -0.05, -1), "t"),
                    Catch::Contains("faults[0].pushes[0].duration_s") && Catch::Contains("> 0"));
  CHECK_THROWS_WITH(ValidateScenario(c, one_push(Vec3(1.0, 12.5, 0.0), 0.05, -1), "t"),
                    Catch::Contains("faults[0].pushes[0].force_N.y") && Catch::Contains("[-10, 10]"));
  CHECK_THROWS_WITH(ValidateScenario(c, one_push(Vec3(1.0, 0.0, 0.0), 0.05, 1.5), "t"),
                    Catch::Contains("faults[0].pushes[0].start.phase") && Catch::Contains("[0, 1)"));
  // The duration is fixed at 0.05 s in the campaign: its box is that one value.
  CHECK_THROWS_WITH(ValidateScenario(c, one_push(Vec3(1.0, 0.0, 0.0), 0.06, -1), "t"),
                    Catch::Contains("faults[0].pushes[0].duration_s"));
  Scenario none;
  CHECK_THROWS_WITH(ValidateScenario(c, none, "t"), Catch::Contains("expected 1 entries"));
  // Shape errors from JSON name the key too.
  CHECK_THROWS_WITH(ScenarioFromJson(nlohmann::json::parse(R"({"faults": [{"pushes": [{"force_N": [1, 2], "duration_s": 0.05}]}]})"), "f.json"),
                    Catch::Contains("f.json") && Catch::Contains("faults[0].pushes[0].force_N"));
  CHECK_THROWS_WITH(ScenarioFromJson(nlohmann::json::parse(R"({"faults": [{"presnt": true}]})"), "f.json"),
                    Catch::Contains("faults[0].presnt") && Catch::Contains("unknown key"));
}

TEST_CASE("The search box exposes the support of every distribution of the campaign") {
  const std::vector<FaultBox> smoke = SearchBox(Shipped("smoke_lipm.yaml"));
  REQUIRE(smoke.size() == 1);
  CHECK(smoke[0].push);
  CHECK(smoke[0].push_form == "cartesian");
  REQUIRE(smoke[0].ranges.size() == 4);
  CHECK(smoke[0].ranges[0].key == "faults[0].pushes[k].force_N.x");
  CHECK(smoke[0].ranges[0].lo == -10.0);
  CHECK(smoke[0].ranges[1].hi == 10.0);
  CHECK(smoke[0].ranges[3].Fixed());
  CHECK(smoke[0].ranges[3].lo == 0.05);
  const std::vector<FaultBox> cat = SearchBox(Shipped("faults_catalogue_lipm.yaml"));
  bool saw_polar = false, saw_channel = false;
  for (const FaultBox& b : cat) {
    saw_polar = saw_polar || b.push_form == "polar";
    saw_channel = saw_channel || (!b.push && !b.ranges.empty());
  }
  CHECK(saw_polar);
  CHECK(saw_channel);
}

namespace {

/// A LIPM that refuses, with an InputError, to advance past 1 s in its eighth episode.
class RefusingPlant final : public Plant {
 public:
  explicit RefusingPlant(std::unique_ptr<Plant> inner) : inner_(std::move(inner)) {}
  std::string Name() const override { return "refusing_lipm"; }
  std::vector<std::string> FaultChannels() const override { return inner_->FaultChannels(); }
  void Reset(const InitialState& s, const RandomStream& rng) override {
    ++resets_;
    inner_->Reset(s, rng);
  }
  Feedback GetFeedback() override { return inner_->GetFeedback(); }
  void AddPush(const Push& p) override { inner_->AddPush(p); }
  void Advance(const StepCommand& cmd, double dt) override {
    if (resets_ == 8 && inner_->GetTruth().t_s > 1.0) throw InputError("refusing_lipm: a value it cannot take");
    inner_->Advance(cmd, dt);
  }
  const Truth& GetTruth() const override { return inner_->GetTruth(); }

 private:
  std::unique_ptr<Plant> inner_;
  int resets_{0};
};

}  // namespace

TEST_CASE("A plant's input error in one episode of 100 is that episode's recorded failure, not the campaign's end") {
  RegisterPlant("refusing_lipm", [](const Campaign& c) {
    return std::make_unique<RefusingPlant>(MakeLipmPlant(c.robot.spec, c.lipm));
  });
  Campaign c = Shipped("smoke_lipm.yaml");
  c.plant = "refusing_lipm";
  c.episodes = 100;
  c.duration_s = 2.0;
  const auto dir = ScratchDir("scenario_plant_error");
  RunOptions o;
  o.db_path = (dir / "r.db").string();
  o.threads = 1;  // one plant: its eighth reset is episode 7
  o.progress = false;
  const RunSummary s = RunCampaign(c, o);
  CHECK(s.complete);
  CHECK(s.episodes == 100);
  CHECK(s.failures == 1);
  auto store = ResultStore::Open(o.db_path, true);
  int ok = 0;
  store->ForEach([&](const EpisodeResult& r) {
    if (r.status == EpisodeStatus::kOk) {
      ++ok;
    } else {
      CHECK(r.index == 7);
      CHECK(r.status == EpisodeStatus::kSolverFailure);
      CHECK(r.figures.error.value_or("").find("plant refused input: refusing_lipm") != std::string::npos);
    }
  });
  CHECK(ok == 99);
}

TEST_CASE("The episode pool returns batches in request order, the same for 1 and 2 threads, and keeps its plants") {
  const Campaign c = Shipped("smoke_lipm.yaml");
  std::vector<EpisodeRequest> requests;
  for (std::int64_t i : {5, 3, 3, 11, 0, 7}) {
    EpisodeRequest q;
    q.index = i;
    requests.push_back(q);
  }
  EpisodePool one(c, 1), two(c, 2);
  const std::vector<EpisodeResult> a = one.RunBatch(requests);
  const std::vector<EpisodeResult> b = two.RunBatch(requests);
  const std::vector<EpisodeResult> b2 = two.RunBatch(requests);  // a second batch on the same workers
  REQUIRE(a.size() == requests.size());
  EpisodeRunner plain(c);
  for (std::size_t k = 0; k < requests.size(); ++k) {
    CHECK(a[k].index == requests[k].index);
    const std::string want = ResultToJson(plain.Run(requests[k].index)).dump();
    CHECK(ResultToJson(a[k]).dump() == want);
    CHECK(ResultToJson(b[k]).dump() == want);
    CHECK(ResultToJson(b2[k]).dump() == want);
  }
}

TEST_CASE("On the GTX-III, a push's phase is measured from the controller's exchange, not the lagging plant's") {
  Campaign c = Shipped("paper_gtx3.yaml");
  c.duration_s = 8.0;  // the first gait cycle from 4.8 s may start as late as 6.4 s, and its phase 0.5 is 0.4 s on
  auto pushed_at = [&](double phase) {
    Scenario s;
    s.noise = {c.seed, 0};
    FaultDraw d;
    PushOccurrence o;
    o.values = {Vec3(0.0, 0.5, 0.0), 0.05, "rect"};
    o.start.kind = PushStart::Kind::kPhase;
    o.start.phase = phase;
    d.pushes = {o};
    s.faults = {d};
    ValidateScenario(c, s, "test");
    EpisodeRequest q;
    q.scenario = s;
    const EpisodeResult r = EpisodeRunner(c).Run(q);
    REQUIRE(ParamsToJson(r.params)["pushes"].size() == 1);
    return ParamsToJson(r.params)["pushes"][0]["t_s"].get<double>();
  };
  const double t0 = pushed_at(0.0), t_half = pushed_at(0.5);
  // 0.5 of the 0.8 s nominal step later: the phases do not collapse onto the trigger's tick.
  CHECK(t_half - t0 == Approx(0.4).margin(1e-9));
  CHECK(t0 >= 4.8);
}

namespace {

/// Runs sampled episode 0 of `campaign` for `duration_s` with its trace and checks, for every
/// push, that the controller stands on the right foot at the tick the push begins (the trace's
/// lambda, which is the controller's support side), that the push starts the controller's step
/// (phase near 0) and that the evidence records the controller's side and step.
void CheckGaitCyclePushesMeetRightExchange(const std::string& campaign, double duration_s) {
  Campaign c = Shipped(campaign);
  c.duration_s = duration_s;
  c.gait.back().until_s = duration_s;
  Trace trace;
  const EpisodeResult r = EpisodeRunner(c).Run(0, &trace);
  const nlohmann::json pushes = ParamsToJson(r.params)["pushes"];
  REQUIRE(pushes.size() >= 2);
  const double dt = c.controller.period_s;
  for (const auto& p : pushes) {
    const double t_s = p["t_s"].get<double>();
    const std::vector<double>* row = nullptr;
    for (const auto& rw : trace.rows)
      if (rw[0] <= t_s + 1e-9 && t_s < rw[0] + dt - 1e-9) row = &rw;
    REQUIRE(row != nullptr);
    INFO(campaign << ": push at " << t_s << " s, trace lambda " << (*row)[1] << ", evidence "
                  << p.dump());
    CHECK((*row)[1] == 1.0);
    CHECK(p["support"] == "right");
    CHECK(p["phase"].get<double>() < 0.05);
    // Each push starts a gait cycle of two controller steps after the last.
    CHECK(p["step"].get<std::int64_t>() % 2 == pushes[0]["step"].get<std::int64_t>() % 2);
  }
}

}  // namespace

TEST_CASE("A gait-cycle push meets the controller's exchange onto the right foot, on the LIPM") {
  CheckGaitCyclePushesMeetRightExchange("paper_lipm.yaml", 8.0);
}

TEST_CASE("A gait-cycle push meets the controller's exchange onto the right foot, on the GTX-III, and its evidence says so") {
  CheckGaitCyclePushesMeetRightExchange("paper_gtx3.yaml", 8.0);
}
