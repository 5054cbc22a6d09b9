#include <catch2/catch.hpp>

#include "store/record_codec.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/runner.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;

namespace {

/// A database of chosen episodes holding one explicit episode of the smoke campaign.
std::string ChosenDb(const Campaign& c, const std::filesystem::path& dir) {
  Manifest m;
  m.campaign_name = c.name;
  m.config = ResolvedJson(c);
  m.config_hash = ConfigHash(c);
  m.episodes = c.episodes;
  m.seed = c.seed;
  const std::string path = (dir / "chosen.db").string();
  auto store = ResultStore::Create(path, m, {{"kind", "envelope"}});
  EpisodeRequest q;
  q.index = 0;
  q.scenario = Scenario{};
  q.scenario->noise = {c.seed, 0};
  q.scenario->faults.resize(c.faults.size());
  q.origin = {{"kind", "envelope"}, {"direction_deg", 0}};
  store->Write({EpisodeRunner(c).Run(q)});
  return path;
}

}  // namespace

TEST_CASE("Resume and merge keep their guarantees for sampled campaigns and refuse a database of chosen episodes") {
  const auto dir = ScratchDir("kinds");
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  const std::string chosen = ChosenDb(c, dir);
  CHECK(ResultStore::Open(chosen, true)->Kind() == "envelope");
  const EpisodeResult row = ResultStore::Open(chosen, true)->Read(0);
  CHECK(OriginToJson(row.origin)["kind"] == "envelope");
  CHECK(ResultToJson(row).contains("origin"));  // a chosen episode's export says where it came from

  RunOptions o;
  o.db_path = chosen;
  o.resume = true;
  o.progress = false;
  CHECK_THROWS_WITH(RunCampaign(c, o), Catch::Contains("cannot resume") && Catch::Contains("chosen episodes"));

  RunOptions s = o;
  s.resume = false;
  s.db_path = (dir / "sampled.db").string();
  RunCampaign(c, s);
  CHECK(ResultStore::Open(s.db_path, true)->Kind() == "sampled");
  CHECK_FALSE(ResultToJson(ResultStore::Open(s.db_path, true)->Read(0)).contains("origin"));
  CHECK_THROWS_WITH(ResultStore::Merge((dir / "merged.db").string(), {s.db_path, chosen}),
                    Catch::Contains("merge refused") && Catch::Contains("chosen episodes"));
  CHECK_FALSE(std::filesystem::exists(dir / "merged.db"));
}
