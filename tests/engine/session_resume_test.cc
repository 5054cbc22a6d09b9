// engine/session.h: chosen scenarios of one campaign through the episode loop, stored and resumed.
#include <catch2/catch.hpp>

#include "engine/engine_test_util.h"  // ScratchDir
#include "engine/session_test_util.h"  // SmokeCampaign, OnePush

#include <filesystem>

#include "engine/session.h"
#include "store/store.h"

using namespace gaitproof;

using gaitproof::testing::OnePush;
const auto Smoke = gaitproof::testing::SmokeCampaign;

TEST_CASE("A resumed session serves the stored rows, runs only the rest, and refuses a row that is not the one asked for") {
  const auto dir = gaitproof::testing::ScratchDir("engine_session_resume");
  ScenarioSessionOptions o;
  o.threads = 1;
  o.db_path = (dir / "chosen.db").string();
  o.kind = "test";
  o.info = {{"test_options", {{"k", 1}}}};
  std::vector<EpisodeResult> first;
  {
    ScenarioSession s = ScenarioSession::Load(Smoke(), o);
    first = s.Run({OnePush(s, 4.0, 0.2), OnePush(s, -6.0, 0.7)});
  }
  // Without resume the database is refused.
  CHECK_THROWS_WITH(ScenarioSession::Load(Smoke(), o), Catch::Contains("already exists"));
  o.resume = true;
  {
    ScenarioSession s = ScenarioSession::Load(Smoke(), o);
    CHECK(s.stored_at_start() == 2);
    const auto again = s.Run({OnePush(s, 4.0, 0.2), OnePush(s, -6.0, 0.7), OnePush(s, 9.0, 0.1)});
    CHECK(s.resumed_episodes() == 2);
    REQUIRE(again.size() == 3);
    CHECK(ResultToJson(again[0]).dump() == ResultToJson(first[0]).dump());
    CHECK(ResultToJson(again[1]).dump() == ResultToJson(first[1]).dump());
    CHECK(again[2].index == 2);
    CHECK(s.store()->Count() == 3);
  }
  {
    ScenarioSession s = ScenarioSession::Load(Smoke(), o);
    CHECK_THROWS_WITH(s.Run({OnePush(s, 4.5, 0.2)}), Catch::Contains("row 0") && Catch::Contains("not the episode"));
  }
  ScenarioSessionOptions other = o;
  other.info = {{"test_options", {{"k", 2}}}};
  CHECK_THROWS_WITH(ScenarioSession::Load(Smoke(), other), Catch::Contains("test_options"));
  other = o;
  other.kind = "another";
  CHECK_THROWS_WITH(ScenarioSession::Load(Smoke(), other), Catch::Contains("cannot resume"));
  Campaign changed = LoadCampaign(Smoke());
  changed.seed = 8;
  CHECK_THROWS_WITH(ScenarioSession(changed, o), Catch::Contains("config hash"));
  CHECK(ResultStore::Open(o.db_path, true)->Count() == 3);
}

TEST_CASE("A row's realised scenario is served from the one asked for when its pushes are a prefix of those asked") {
  const nlohmann::json p1 = {{"force_N", {1.0, 2.0, 0.0}}, {"duration_s", 0.05}, {"profile", "rect"}};
  const nlohmann::json p2 = {{"force_N", {0.0, -3.0, 0.0}}, {"duration_s", 0.05}, {"profile", "rect"}};
  const nlohmann::json noise = {{"seed", 7}, {"index", 0}};
  auto sc = [&](nlohmann::json pushes) {
    return nlohmann::json{{"noise", noise}, {"faults", {{{"present", true}, {"pushes", pushes}}}}};
  };
  CHECK(ScenarioServedFrom(sc({p1, p2}), sc({p1, p2})));
  CHECK(ScenarioServedFrom(sc({p1, p2}), sc({p1})));            // fell before the second trigger
  CHECK(ScenarioServedFrom(sc({p1, p2}), {{"noise", noise}, {"faults", {{{"present", true}}}}}));
  CHECK_FALSE(ScenarioServedFrom(sc({p1}), sc({p1, p2})));
  CHECK_FALSE(ScenarioServedFrom(sc({p1, p2}), sc({p2})));
  nlohmann::json other_noise = sc({p1});
  other_noise["noise"]["index"] = 1;
  CHECK_FALSE(ScenarioServedFrom(sc({p1}), other_noise));
}
