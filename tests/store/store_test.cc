#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <limits>

#include "store/record_codec.h"
#include "core/error.h"
#include "store/store.h"

using namespace gaitproof;

namespace {
std::string TempDb(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "gaitproof_store_test";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p.string();
}

EpisodeResult MakeResult(std::int64_t i) {
  EpisodeResult r;
  r.index = i;
  r.seed = 7;
  PushRecord p;
  p.t_s = 4.8;
  p.force_N = {1.0, -2.0, 0.5};
  r.params.drawn = true;
  r.params.pushes = {p};
  r.fell = (i % 2) == 1;
  if (r.fell) r.t_fall_s = 5.25;
  r.status = EpisodeStatus::kOk;
  r.steps = 24 + i;
  r.sim_time_s = 20.0;
  Verdict v;
  v.requirement_id = "ZMP-01";
  v.monitor = "zmp_in_support_polygon";
  v.worst_margin = 0.0125 * static_cast<double>(i);
  v.n_samples = 2500;
  r.verdicts.push_back(v);
  Verdict c = v;
  c.requirement_id = "CP-01";
  c.worst_margin = std::numeric_limits<double>::infinity();
  c.first_violation_s = 6.0;
  r.verdicts.push_back(c);
  r.wall_time_s = 0.123;
  return r;
}
}  // namespace

TEST_CASE("Results store round-trips episodes and the manifest") {
  const std::string path = TempDb("roundtrip.db");
  Manifest m;
  m.campaign_name = "unit";
  m.config = {{"a", 1}, {"b", {1.5, 2.5}}};
  m.config_hash = "abc";
  m.episodes = 3;
  m.seed = 7;
  {
    auto store = ResultStore::Create(path, m);
    store->Write({MakeResult(2), MakeResult(0)});
    store->Write({MakeResult(1)});
  }
  CHECK_THROWS_AS(ResultStore::Create(path, m), InputError);
  auto store = ResultStore::Open(path, true);
  const Manifest back = store->ReadManifest();
  CHECK(back.campaign_name == "unit");
  CHECK(back.config == m.config);
  CHECK(store->Count() == 3);
  CHECK(store->Indices() == std::vector<std::int64_t>{0, 1, 2});
  std::vector<std::int64_t> seen;
  store->ForEach([&](const EpisodeResult& r) {
    seen.push_back(r.index);
    CHECK(ResultToJson(r) == ResultToJson(MakeResult(r.index)));
  });
  CHECK(seen == std::vector<std::int64_t>{0, 1, 2});
  const EpisodeResult one = store->Read(1);
  CHECK(one.fell);
  REQUIRE(one.verdicts.size() == 2);
  CHECK(one.verdicts[0].requirement_id == "ZMP-01");
  CHECK(one.verdicts[1].worst_margin == std::numeric_limits<double>::infinity());
  CHECK_THROWS_AS(store->Read(99), InputError);
  // A duplicate index is refused and the batch is rolled back.
  auto rw = ResultStore::Open(path, false);
  CHECK_THROWS(rw->Write({MakeResult(3), MakeResult(1)}));
  CHECK(rw->Count() == 3);
}

TEST_CASE("Opening something that is not a results database is an input error") {
  CHECK_THROWS_AS(ResultStore::Open("/nonexistent/x.db", true), InputError);
  const std::string path = TempDb("notadb.db");
  { FILE* f = std::fopen(path.c_str(), "w"); std::fputs("hello", f); std::fclose(f); }
  CHECK_THROWS_AS(ResultStore::Open(path, true), InputError);
}
