// engine/session.h: chosen scenarios of one campaign through the episode loop, stored and resumed.
#include <catch2/catch.hpp>

#include "store/record_codec.h"
#include "engine/engine_test_util.h"  // ScratchDir
#include "engine/session_test_util.h"  // SmokeCampaign, OnePush

#include <filesystem>

#include "engine/session.h"
#include "engine/sweep.h"
#include "store/store.h"

using namespace gaitproof;

using gaitproof::testing::OnePush;
const auto Smoke = gaitproof::testing::SmokeCampaign;

TEST_CASE("A scenario session runs chosen scenarios, returns verdicts in order and stores every episode") {
  const auto dir = gaitproof::testing::ScratchDir("engine_session");
  ScenarioSessionOptions o;
  o.threads = 2;
  o.db_path = (dir / "chosen.db").string();
  o.kind = "test";
  ScenarioSession s = ScenarioSession::Load(Smoke(), o);
  const std::vector<Scenario> sc = {OnePush(s, 0.0, 0.0), OnePush(s, 10.0, 0.5), OnePush(s, -10.0, 0.9)};
  const std::vector<EpisodeResult> r = s.Run(sc);
  REQUIRE(r.size() == 3);
  for (std::size_t i = 0; i < r.size(); ++i) {
    CHECK(r[i].index == static_cast<std::int64_t>(i));
    CHECK(FindVerdict(r[i], "FALL-01") != nullptr);
    CHECK(OriginToJson(r[i].origin)["kind"] == "test");
  }
  CHECK(FindVerdict(r[0], "NO-SUCH") == nullptr);
  CHECK(ParamsToJson(r[1].params)["pushes"][0]["force_N"][1] == 10.0);
  // A second call appends after the first.
  const std::vector<EpisodeResult> more = s.Run({OnePush(s, 5.0, 0.25)}, {{{"kind", "test"}, {"step", 2}}});
  CHECK(more[0].index == 3);
  CHECK(OriginToJson(more[0].origin)["step"] == 2);
  REQUIRE(s.store() != nullptr);
  CHECK(s.store()->Count() == 4);
  CHECK(s.store()->Kind() == "test");
  // The stored row is the result.
  CHECK(ResultToJson(s.store()->Read(1)).dump() == ResultToJson(r[1]).dump());

  // One invalid scenario refuses the whole call before anything runs.
  CHECK_THROWS_WITH(s.Run({OnePush(s, 1.0, 0.1), OnePush(s, 1.0, 1.5)}),
                    Catch::Contains("scenario 1") && Catch::Contains("start.phase"));
  CHECK(s.store()->Count() == 4);
}

TEST_CASE("A scenario session runs sampled episodes exactly as the campaign runner does") {
  ScenarioSession s = ScenarioSession::Load(Smoke());
  const std::vector<EpisodeResult> r = s.RunSampled({2, 0});
  EpisodeRunner runner(s.campaign());
  CHECK(ResultToJson(r[0]).dump() == ResultToJson(runner.Run(2)).dump());
  CHECK(ResultToJson(r[1]).dump() == ResultToJson(runner.Run(0)).dump());
  CHECK_THROWS_AS(s.RunSampled({-1}), InputError);
  CHECK(s.store() == nullptr);
  CHECK_THROWS_AS(ScenarioSession::Load(Smoke() + ".missing"), InputError);
}

TEST_CASE("A session refuses a sweep campaign and runs one of its points") {
  Campaign c = LoadCampaign(Smoke());
  SweepAxis axis;
  axis.name = "mass";
  axis.paths = {"robot.mass_kg"};
  axis.values = {4.3, 5.3};
  c.sweep = {axis};
  CHECK_THROWS_WITH(ScenarioSession(c), Catch::Contains("key 'sweep'"));
  const Campaign point = CampaignAt(c, {5.3}, "test", "point");
  CHECK(point.sweep.empty());
  CHECK(point.robot.spec.mass_kg == 5.3);
  ScenarioSession s(point);
  const std::vector<EpisodeResult> r = s.RunSampled({0});
  REQUIRE(r.size() == 1);
  CHECK(r[0].status == EpisodeStatus::kOk);
}
