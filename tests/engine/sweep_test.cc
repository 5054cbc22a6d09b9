// Sweeps (engine/sweep.h): every point runs the same episodes; row p·E + i is episode i of the
// campaign at point p; resume, shards and replay work on the rows; bad axes are refused naming
// their key.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "store/record_codec.h"
#include "core/error.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/runner.h"
#include "engine/sweep.h"
#include "store/store.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;
using gaitproof::testing::WriteCampaign;

namespace {

/// An 8 s pushed walk with `extra` appended (a sweep, or a fixed parameter).
std::string Body(const std::string& extra, int episodes = 6) {
  return "name: sweep-test\nplant: lipm\nlipm: {integrator: closed_form}\n"
         "controller: {kind: capture_step, period_s: 0.008}\n"
         "gait:\n  - {until_s: 8.0, vx_mps: 0.0625}\nduration_s: 8.0\nepisodes: " + std::to_string(episodes) +
         "\nseed: 11\n"
         "faults:\n  - channel: push.com\n    trigger: {every: gait_cycle, from_s: 1.6}\n"
         "    force_N: {x: {uniform: [-12, 12]}, y: {uniform: [-12, 12]}, z: 0.0}\n    pulse_s: 0.05\n" + extra;
}

const std::string kZmpAxis =
    "sweep:\n  - name: zmp_y\n    paths:\n      - robot.limits.zmp_y_m[1]\n      - -robot.limits.zmp_y_m[0]\n"
    "    values: [0.015, 0.025]\n";

RunOptions Options(const std::string& db, int threads) {
  RunOptions o;
  o.db_path = db;
  o.threads = threads;
  o.progress = false;
  return o;
}

/// A result's export line without what makes it a sweep's row (index, params.sweep).
nlohmann::json WithoutSweep(const EpisodeResult& r) {
  nlohmann::json j = ResultToJson(r);
  j.erase("index");
  j["params"].erase("sweep");
  return j;
}

std::string LoadError(const std::filesystem::path& dir, const std::string& extra) {
  const std::string file = WriteCampaign(dir, "bad.yaml", Body(extra));
  try {
    LoadCampaign(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("A sweep's row p*E+i is episode i of the campaign at point p, with the same pushes at every point") {
  const auto dir = ScratchDir("sweep_points");
  const Campaign c = LoadCampaign(WriteCampaign(dir, "sweep.yaml", Body(kZmpAxis)));
  REQUIRE(SweepPointCount(c) == 2);
  REQUIRE(TotalEpisodes(c) == 12);
  const std::string db = (dir / "sweep.db").string();
  const RunSummary s = RunCampaign(c, Options(db, 2));
  CHECK(s.complete);
  CHECK(s.episodes == 12);
  auto store = ResultStore::Open(db, true);
  CHECK(store->ReadManifest().episodes == 12);

  // Each point equals the campaign written with that point's values and no sweep.
  const std::vector<double> limits = {0.015, 0.025};
  std::int64_t differing_outcomes = 0;
  for (std::size_t p = 0; p < limits.size(); ++p) {
    Campaign at = LoadCampaign(WriteCampaign(dir, "point" + std::to_string(p) + ".yaml", Body("")));
    at.robot.spec.limits.zmp_y_m = {-limits[p], limits[p]};
    EpisodeRunner runner(at);
    for (std::int64_t i = 0; i < c.episodes; ++i) {
      const EpisodeResult row = store->Read(static_cast<std::int64_t>(p) * c.episodes + i);
      EpisodeRequest request;
      request.index = i;
      const EpisodeResult alone = runner.Run(request, nullptr);
      CHECK(WithoutSweep(row) == WithoutSweep(alone));
      CHECK(ParamsToJson(row.params)["sweep"]["point"] == p);
      CHECK(ParamsToJson(row.params)["sweep"]["episode"] == i);
      CHECK(ParamsToJson(row.params)["sweep"]["values"]["zmp_y"] == limits[p]);
      CHECK(OriginToJson(row.origin) == SampledOrigin(static_cast<std::int64_t>(p) * c.episodes + i));
      // Common random numbers: the same push forces at both points.
      const EpisodeResult other = store->Read((1 - static_cast<std::int64_t>(p)) * c.episodes + i);
      REQUIRE(ParamsToJson(row.params)["pushes"].size() >= 1);
      CHECK(ParamsToJson(row.params)["pushes"][0]["force_N"] == ParamsToJson(other.params)["pushes"][0]["force_N"]);
      if (row.fell != other.fell) ++differing_outcomes;
    }
  }
  // The axis changes something (the wider limit saves episodes at ±12 N).
  CHECK(differing_outcomes > 0);
}

TEST_CASE("A sweep resumed, or run as shards and merged, gives the export of one run") {
  const auto dir = ScratchDir("sweep_resume");
  const Campaign c = LoadCampaign(WriteCampaign(dir, "sweep.yaml", Body(kZmpAxis, 5)));
  const std::string whole = (dir / "whole.db").string();
  RunCampaign(c, Options(whole, 1));
  const std::string text = gaitproof::testing::ExportText(whole);

  std::vector<std::string> shards;
  for (std::int64_t k = 0; k < 3; ++k) {
    RunOptions o = Options((dir / ("s" + std::to_string(k) + ".db")).string(), 2);
    o.shard = {k, 3};
    const RunSummary s = RunCampaign(c, o);
    CHECK(s.complete);
    CHECK(s.expected == ShardSpec{k, 3}.Size(10));
    for (auto i : ResultStore::Open(o.db_path, true)->Indices()) CHECK(i % 3 == k);
    shards.push_back(o.db_path);
  }
  const std::string merged = (dir / "merged.db").string();
  ResultStore::Merge(merged, shards);
  CHECK(gaitproof::testing::ExportText(merged) == text);

  // A partial database with holes in both points.
  const std::string partial = (dir / "partial.db").string();
  {
    auto src = ResultStore::Open(whole, true);
    auto dst = ResultStore::Create(partial, src->ReadManifest());
    std::vector<EpisodeResult> some;
    for (std::int64_t i : {0, 3, 4, 6, 9}) some.push_back(src->Read(i));
    dst->Write(some);
  }
  RunOptions o = Options(partial, 2);
  o.resume = true;
  const RunSummary s = RunCampaign(c, o);
  CHECK(s.ran == 5);
  CHECK(s.complete);
  CHECK(gaitproof::testing::ExportText(partial) == text);
}

TEST_CASE("A scaled axis multiplies the campaign's own values, a range axis spans its ends") {
  const auto dir = ScratchDir("sweep_scale");
  const Campaign c = LoadCampaign(WriteCampaign(
      dir, "sweep.yaml",
      Body("sweep:\n  - {name: pulse, path: 'faults[0].pulse_s', scale: true, values: [0.5, 2]}\n"
           "  - {path: robot.mass_kg, range: [4.0, 5.0], count: 3}\n")));
  REQUIRE(SweepPointCount(c) == 6);
  CHECK(c.sweep[1].values == std::vector<double>{4.0, 4.5, 5.0});
  CHECK(c.sweep[1].name == "robot.mass_kg");
  const std::vector<SweepPoint> points = SweepPoints(c, "test");
  // Row-major, the last axis fastest.
  CHECK(points[0].values == std::vector<double>{0.5, 4.0});
  CHECK(points[2].values == std::vector<double>{0.5, 5.0});
  CHECK(points[3].values == std::vector<double>{2.0, 4.0});
  CHECK(points[3].campaign.faults[0].push().pulse_s.Min() == Approx(0.1).epsilon(1e-15));
  CHECK(points[0].campaign.faults[0].push().pulse_s.Min() == Approx(0.025).epsilon(1e-15));
  CHECK(points[0].campaign.faults[0].push().pulse_s.Is<dist::Fixed>());
  CHECK(points[4].campaign.robot.spec.mass_kg == 4.5);
  CHECK(points[4].campaign.sweep.empty());
  CHECK(SweepValuesJson(c, points[4].values) == nlohmann::json{{"pulse", 2.0}, {"robot.mass_kg", 4.5}});
  // A campaign without a sweep keeps its resolved form (and so its config hash).
  const Campaign plain = LoadCampaign(WriteCampaign(dir, "plain.yaml", Body("")));
  CHECK_FALSE(ResolvedJson(plain).contains("sweep"));
  CHECK(TotalEpisodes(plain) == plain.episodes);
}

TEST_CASE("Bad sweep axes are refused naming the key") {
  const auto dir = ScratchDir("sweep_bad");
  struct Case {
    std::string extra, named, what;
  };
  const std::vector<Case> cases = {
      {"sweep:\n  - {path: robot.no_such_key, values: [1, 2]}\n", "sweep[0].paths[0]", "not a parameter"},
      {"sweep:\n  - {path: robot.limits.nope.x, values: [1, 2]}\n", "sweep[0].paths[0]", "has no key 'nope'"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4.8]}\n", "values", "at least 2 values"},
      {"sweep:\n  - {path: robot.mass_kg, range: [4, 5]}\n", "count", "missing 'count'"},
      {"sweep:\n  - {path: robot.mass_kg, range: [5, 4], count: 3}\n", "range", "lo < hi"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4, 5], count: 3}\n", "count", "goes with 'range'"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4, 4]}\n", "values[1]", "appears twice"},
      {"sweep:\n  - {values: [4, 5]}\n", "sweep[0]", "missing 'path'"},
      {"sweep:\n  - {path: seed, values: [1, 2]}\n", "sweep[0].paths[0]", "cannot be swept"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4, 5]}\n  - {path: robot.mass_kg, values: [1, 2]}\n",
       "sweep[1].name", "used twice"},
      {"sweep:\n  - {path: 'robot.limits.zmp_y_m[7]', values: [0.01, 0.02]}\n", "sweep[0].paths[0]", "no [7]"},
      {"sweep:\n  - {path: robot.limits.zmp_y_m, values: [0.01, 0.02]}\n", "sweep[0].paths[0]", "a list"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4, -1]}\n", "sweep", "sweep point 1"},
      {"sweep:\n  - {path: robot.mass_kg, values: [4, 5], colour: red}\n", "colour", "unknown"},
      {"sweep:\n  - {path: robot.mass_kg, range: [4, 5], count: 11}\n  - {path: robot.com_height_m, range: [0.2, 0.3], count: 10}\n",
       "sweep", "110 points; at most 100"},
  };
  for (const auto& k : cases) {
    const std::string e = LoadError(dir, k.extra);
    INFO(k.extra << " -> " << e);
    CHECK_THAT(e, Catch::Contains("bad.yaml"));
    CHECK_THAT(e, Catch::Contains(k.named));
    CHECK_THAT(e, Catch::Contains(k.what));
  }
}

TEST_CASE("SetJsonPath walks keys and list elements and says which step does not exist") {
  nlohmann::json doc = {{"a", {{"b", {1.0, 2.0, {{"c", 3.0}}}}}}};
  SetJsonPath(&doc, "a.b[1]", 5.0);
  CHECK(doc["a"]["b"][1] == 5.0);
  SetJsonPath(&doc, "a.b[2].c", 2.0, true);
  CHECK(doc["a"]["b"][2]["c"] == 6.0);
  SetJsonPath(&doc, "a.d", 1.0);  // a key the document omits (a default)
  CHECK(doc["a"]["d"] == 1.0);
  CHECK_THROWS_WITH(SetJsonPath(&doc, "a.x.y", 1.0), Catch::Contains("'a' has no key 'x' (its keys: b, d)"));
  CHECK_THROWS_WITH(SetJsonPath(&doc, "a.b[3]", 1.0), Catch::Contains("has 3 elements, no [3]"));
  CHECK_THROWS_WITH(SetJsonPath(&doc, "a.b[x]", 1.0), Catch::Contains("list index"));
  CHECK_THROWS_WITH(SetJsonPath(&doc, "a..b", 1.0), Catch::Contains("expected a key"));
  CHECK_THROWS_WITH(SetJsonPath(&doc, "a.", 1.0), Catch::Contains("ends with '.'"));
  SetJsonPath(&doc, "a.d", 2.0, true);  // a number there: scaled
  CHECK(doc["a"]["d"] == 2.0);
  CHECK_THROWS_WITH(SetJsonPath(&doc, "a.e", 2.0, true), Catch::Contains("not set"));
  // A distribution scaled: the random variable scaled.
  nlohmann::json f = {{"u", {{"uniform", {-8.0, 8.0}}}}, {"n", {{"normal", {{"mean", 1.0}, {"std", 0.5}}}}}};
  SetJsonPath(&f, "u", 0.5, true);
  SetJsonPath(&f, "n", 3.0, true);
  CHECK(f["u"]["uniform"] == nlohmann::json{-4.0, 4.0});
  CHECK(f["n"]["normal"]["std"] == 1.5);
  CHECK(f["n"]["normal"]["mean"] == 3.0);
}
