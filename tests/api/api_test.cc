// include/gaitproof/gaitproof.h: the public API's own types run the same episodes as the engine's
// scenario session (engine/session.h) given the same scenarios in the engine's types.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/engine_test_util.h"  // ScratchDir
#include "engine/session.h"
#include "gaitproof/gaitproof.h"
#include "store/store.h"

namespace gp = gaitproof::api;

namespace {
std::string Smoke() { return std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"; }

/// The engine's scenario for a push of `fy` N at `phase`, written out in the engine's types.
gaitproof::Scenario EnginePush(const gaitproof::ScenarioSession& s, double fy, double phase, const char* profile) {
  gaitproof::Scenario sc = s.EmptyScenario();
  gaitproof::PushOccurrence o;
  o.values = {gaitproof::Vec3(0.0, fy, 0.0), 0.05, profile};
  o.start.kind = gaitproof::PushStart::Kind::kPhase;
  o.start.phase = phase;
  sc.faults[0].pushes = {o};
  return sc;
}
}  // namespace

TEST_CASE("The API's scenarios run the episodes the engine runs for the same values, stored with the session's label") {
  const auto dir = gaitproof::testing::ScratchDir("api_public");
  gp::SessionOptions o;
  o.threads = 2;
  o.db_path = (dir / "api.db").string();
  o.label = "test:api";
  gp::Session s = gp::Session::Load(Smoke(), o);
  CHECK(s.CampaignName() == "smoke-lipm");
  const std::vector<gp::FaultBox> box = s.Box();
  REQUIRE_FALSE(box.empty());
  CHECK(box[0].push);
  CHECK(box[0].push_form != gp::PushForm::kNotAPush);
  gp::Scenario a = s.EmptyScenario();
  REQUIRE(a.faults.size() == box.size());
  CHECK(a.faults[0].pushes.empty());
  gp::Scenario b = a;
  a.faults[0].pushes.push_back(gp::PushOccurrence::AtPhase(0.5, {0.0, 9.0, 0.0}, 0.05));
  b.faults[0].pushes.push_back(gp::PushOccurrence::AtPhase(0.25, {0.0, -9.0, 0.0}, 0.05, gp::PushProfile::kHalfSine));
  CHECK(a.faults[0].pushes[0].timing == gp::PushTiming::kAtPhase);
  const std::vector<gp::EpisodeOutcome> r = s.Run({a, b});
  REQUIRE(r.size() == 2);

  gaitproof::ScenarioSession engine = gaitproof::ScenarioSession::Load(Smoke());
  const std::vector<gaitproof::EpisodeResult> e =
      engine.Run({EnginePush(engine, 9.0, 0.5, "rect"), EnginePush(engine, -9.0, 0.25, "half_sine")});
  for (std::size_t i = 0; i < r.size(); ++i) {
    CHECK(r[i].index == static_cast<std::int64_t>(i));
    CHECK(r[i].fell == e[i].fell);
    CHECK(r[i].steps == e[i].steps);
    CHECK(r[i].sim_time_s == e[i].sim_time_s);
    REQUIRE(r[i].verdicts.size() == e[i].verdicts.size());
    for (std::size_t k = 0; k < r[i].verdicts.size(); ++k) {
      CHECK(r[i].verdicts[k].requirement_id == e[i].verdicts[k].requirement_id);
      CHECK(r[i].verdicts[k].passed == e[i].verdicts[k].passed);
      CHECK(r[i].verdicts[k].worst_margin == e[i].verdicts[k].worst_margin);
    }
    REQUIRE(r[i].Find("FALL-01") != nullptr);
    CHECK(r[i].Find("FALL-01")->passed == !r[i].fell);
  }
  CHECK(r[0].Find("NO-SUCH") == nullptr);
  auto store = gaitproof::ResultStore::Open(o.db_path, true);
  CHECK(store->Count() == 2);
  CHECK(store->Kind() == "test:api");
}

TEST_CASE("The API refuses bad input with its own InputError, naming the field") {
  CHECK_THROWS_AS(gp::Session::Load(Smoke() + ".missing"), gp::InputError);
  gp::Session s = gp::Session::Load(Smoke());
  gp::Scenario bad = s.EmptyScenario();
  bad.faults[0].pushes.push_back(gp::PushOccurrence::AtPhase(1.5, {0.0, 1.0, 0.0}, 0.05));
  CHECK_THROWS_WITH(s.Validate(bad), Catch::Contains("start.phase"));
  CHECK_THROWS_AS(s.Run({bad}), gp::InputError);
  CHECK_THROWS_AS(s.RunSampled({-1}), gp::InputError);
  const std::vector<gp::EpisodeOutcome> sampled = s.RunSampled({0});
  REQUIRE(sampled.size() == 1);
  CHECK(sampled[0].status == gp::EpisodeStatus::kOk);
}
