#include <catch2/catch.hpp>

#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/runner.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;

namespace {
std::string Export(const std::string& db) { return gaitproof::testing::ExportText(db); }
}  // namespace

TEST_CASE("The same campaign gives the same export with 1 and 2 threads, and replay reproduces rows") {
  const auto dir = ScratchDir("threads");
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  RunOptions one;
  one.db_path = (dir / "one.db").string();
  one.threads = 1;
  one.progress = false;
  RunOptions two = one;
  two.db_path = (dir / "two.db").string();
  two.threads = 2;
  const RunSummary s1 = RunCampaign(c, one);
  const RunSummary s2 = RunCampaign(c, two);
  CHECK(s1.episodes == c.episodes);
  CHECK(s2.episodes == c.episodes);
  CHECK(s1.falls == s2.falls);
  const std::string e1 = Export(one.db_path), e2 = Export(two.db_path);
  CHECK(!e1.empty());
  CHECK(e1 == e2);

  // The manifest holds the resolved campaign and its hash; replaying from it reproduces rows.
  auto store = ResultStore::Open(one.db_path, true);
  const Manifest m = store->ReadManifest();
  CHECK(m.config_hash == ConfigHash(c));
  const Campaign back = LoadResolvedCampaign(m.config, "manifest");
  EpisodeRunner runner(back);
  for (std::int64_t i : {0, 7, 23}) {
    Trace t;
    CHECK(ResultToJson(runner.Run(i, &t)) == ResultToJson(store->Read(i)));
  }
  // Refuses to overwrite an existing database.
  CHECK_THROWS_AS(RunCampaign(c, one), InputError);
}
