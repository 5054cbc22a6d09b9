#include <catch2/catch.hpp>

#include "engine/engine_test_util.h"  // ScratchDir

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/envelope.h"
#ifdef GAITPROOF_HAVE_FALSIFY
#include "analysis/falsify.h"
#endif
#ifdef GAITPROOF_HAVE_ESTIMATE
#include "analysis/estimate.h"
#endif
#include "store/store.h"

using namespace gaitproof;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Every stored row, as the export writes it, in index order, and whether the rows are 0..n-1.
std::string Rows(const std::string& db, bool* contiguous = nullptr) {
  auto store = ResultStore::Open(db, true);
  std::string out;
  store->ForEach([&](const EpisodeResult& r) { out += ResultToJson(r).dump() + "\n"; }, true);
  if (contiguous) {
    const auto idx = store->Indices();
    *contiguous = true;
    for (std::size_t i = 0; i < idx.size(); ++i) *contiguous = *contiguous && idx[i] == static_cast<std::int64_t>(i);
  }
  return out;
}

/// A JSON output without what differs between runs of one search (wall time, paths).
std::string Deterministic(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(Slurp(path));
  j.erase("wall_time_s");
  j.erase("replay");
  return j.dump();
}

EnvelopeOptions SmallEnvelope(const std::filesystem::path& dir, int threads) {
  EnvelopeOptions o;
  o.directions = 4;
  o.phases = 2;
  o.resolution_Ns = 0.05;
  o.max_impulse_Ns = 3.0;
  o.run.progress = false;
  o.run.threads = threads;
  o.run.out_dir = dir.string();
  return o;
}

Campaign Smoke() { return LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"); }

}  // namespace

TEST_CASE("An envelope cut twice and resumed equals the uninterrupted envelope, with 1 or 2 threads, no row twice") {
  const Campaign c = Smoke();
  const auto whole = gaitproof::testing::ScratchDir("envelope_resume_whole");
  const EnvelopeResult a = RunEnvelope(c, SmallEnvelope(whole, 2));
  REQUIRE_FALSE(a.interrupted);
  REQUIRE(a.episodes > 30);
  const std::string csv = Slurp(a.csv_path), rows = Rows(a.db_path), json = Deterministic(a.json_path);

  // One thread: the same search.
  const auto one = gaitproof::testing::ScratchDir("envelope_resume_one");
  const EnvelopeResult b = RunEnvelope(c, SmallEnvelope(one, 1));
  CHECK(Slurp(b.csv_path) == csv);
  CHECK(Rows(b.db_path) == rows);
  CHECK(Deterministic(b.json_path) == json);

  // Cut after 10 episodes (2 threads), again after 25 (1 thread), then to the end (2 threads).
  const auto cut = gaitproof::testing::ScratchDir("envelope_resume_cut");
  EnvelopeOptions o = SmallEnvelope(cut, 2);
  o.run.stop_after_episodes = 10;
  const EnvelopeResult r1 = RunEnvelope(c, o);
  CHECK(r1.interrupted);
  CHECK(r1.episodes >= 10);
  CHECK(r1.episodes < a.episodes);
  CHECK_FALSE(std::filesystem::exists(r1.csv_path));
  CHECK_FALSE(ResultStore::Open(r1.db_path, true)->IsComplete());
  // Without --resume the stored search is refused.
  CHECK_THROWS_WITH(RunEnvelope(c, SmallEnvelope(cut, 2)), Catch::Contains("--resume"));

  o = SmallEnvelope(cut, 1);
  o.run.resume = true;
  o.run.stop_after_episodes = 25;
  const EnvelopeResult r2 = RunEnvelope(c, o);
  CHECK(r2.interrupted);
  CHECK(r2.resumed_episodes == r1.episodes);
  CHECK(r2.episodes >= 25);

  o = SmallEnvelope(cut, 2);
  o.run.resume = true;
  const EnvelopeResult r3 = RunEnvelope(c, o);
  REQUIRE_FALSE(r3.interrupted);
  CHECK(r3.resumed_episodes == r2.episodes);
  CHECK(r3.episodes == a.episodes);
  bool contiguous = false;
  CHECK(Rows(r3.db_path, &contiguous) == rows);
  CHECK(contiguous);
  CHECK(Slurp(r3.csv_path) == csv);
  CHECK(Deterministic(r3.json_path) == json);
  CHECK(ResultStore::Open(r3.db_path, true)->IsComplete());

  // Resuming a complete search runs nothing and writes the same outputs again.
  const EnvelopeResult r4 = RunEnvelope(c, o);
  CHECK(r4.resumed_episodes == a.episodes);
  CHECK(Slurp(r4.csv_path) == csv);

  // Resuming with options that change the search is refused, naming what differs.
  EnvelopeOptions other = SmallEnvelope(cut, 2);
  other.run.resume = true;
  other.directions = 5;
  CHECK_THROWS_WITH(RunEnvelope(c, other), Catch::Contains("cannot resume") && Catch::Contains("envelope_options"));
  other = SmallEnvelope(cut, 2);
  other.run.resume = true;
  other.max_impulse_Ns = 2.5;
  CHECK_THROWS_WITH(RunEnvelope(c, other), Catch::Contains("cannot resume"));
}

#ifdef GAITPROOF_HAVE_FALSIFY
TEST_CASE("A falsification cut and resumed equals the uninterrupted one, for each optimizer") {
  const Campaign c = Smoke();
  for (const char* optimizer : {"cmaes", "xnes", "random"}) {
    INFO(optimizer);
    FalsifyOptions o;
    o.requirement = "FALL-01";
    o.budget = 60;
    o.seed = 4;
    o.optimizer = optimizer;
    o.minimise_impulse = true;  // runs to the budget: the cut lands mid-search
    o.run.progress = false;
    o.run.threads = 2;
    const auto whole = gaitproof::testing::ScratchDir(std::string("falsify_resume_whole_") + optimizer);
    o.run.out_dir = whole.string();
    const FalsifyResult a = RunFalsify(c, o);
    REQUIRE_FALSE(a.interrupted);
    CHECK(a.episodes == 60);

    const auto cut = gaitproof::testing::ScratchDir(std::string("falsify_resume_cut_") + optimizer);
    o.run.out_dir = cut.string();
    o.run.stop_after_episodes = 20;
    o.run.threads = 1;
    const FalsifyResult r1 = RunFalsify(c, o);
    CHECK(r1.interrupted);
    CHECK(r1.episodes >= 20);
    CHECK(r1.episodes < 60);
    CHECK_FALSE(std::filesystem::exists(r1.json_path));
    o.run.stop_after_episodes = 0;
    o.run.resume = true;
    o.run.threads = 2;
    const FalsifyResult r2 = RunFalsify(c, o);
    REQUIRE_FALSE(r2.interrupted);
    CHECK(r2.resumed_episodes == r1.episodes);
    bool contiguous = false;
    CHECK(Rows(r2.db_path, &contiguous) == Rows(a.db_path));
    CHECK(contiguous);
    CHECK(Deterministic(r2.json_path) == Deterministic(a.json_path));
    CHECK(r2.best_so_far == a.best_so_far);

    // Another seed is another search: refused.
    o.seed = 5;
    CHECK_THROWS_WITH(RunFalsify(c, o), Catch::Contains("cannot resume") && Catch::Contains("falsify_options"));
  }
}
#endif

#ifdef GAITPROOF_HAVE_ESTIMATE
TEST_CASE("An estimate cut and resumed equals the uninterrupted one, for each method, no row twice") {
  // The paper protocol at ±7.9 N (closed form; FALL-01 p ≈ 2e-3): subset simulation runs levels
  // past the first. (NAIS is refused beyond 10 dimensions; the protocol has 30.)
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/paper_lipm_7.9N.yaml");
  for (const char* method : {"subset", "mc"}) {
    INFO(method);
    auto options = [&](const std::filesystem::path& dir, int threads) {
      EstimateOptions o;
      o.requirement = "FALL-01";
      o.settings.method = method;
      o.settings.seed = 3;
      o.settings.per_level = 100;
      o.settings.budget = 400;
      o.run.threads = threads;
      o.run.progress = false;
      o.run.out_dir = dir.string();
      return o;
    };
    const auto whole = gaitproof::testing::ScratchDir(std::string("estimate_resume_whole_") + method);
    const EstimateResult a = RunEstimate(c, options(whole, 2));
    REQUIRE_FALSE(a.interrupted);
    REQUIRE(a.estimate.evaluations > 200);  // the cut below lands before the method ends
    // The record without its wall time and the replay commands (they name the folder).
    auto record = [](const std::string& path) {
      nlohmann::json j = nlohmann::json::parse(Slurp(path));
      j.erase("wall_time_s");
      for (auto& f : j["failure_samples"]) f.erase("replay");
      return j.dump();
    };
    const std::string rows = Rows(a.db_path), json = record(a.json_path);
    INFO(a.estimate.failures << " failures in " << a.estimate.evaluations << " episodes");

    // Cut after the first batch (2 threads), then continued to the end on 1 thread.
    const auto cut = gaitproof::testing::ScratchDir(std::string("estimate_resume_cut_") + method);
    EstimateOptions o = options(cut, 2);
    o.run.stop_after_episodes = 100;
    const EstimateResult r1 = RunEstimate(c, o);
    CHECK(r1.interrupted);
    CHECK(r1.stored == 100);
    CHECK_FALSE(std::filesystem::exists(r1.json_path));
    CHECK_FALSE(ResultStore::Open(r1.db_path, true)->IsComplete());
    CHECK_THROWS_WITH(RunEstimate(c, options(cut, 2)), Catch::Contains("--resume"));

    o = options(cut, 1);
    o.run.resume = true;
    const EstimateResult r2 = RunEstimate(c, o);
    REQUIRE_FALSE(r2.interrupted);
    CHECK(r2.resumed_episodes == 100);
    CHECK(r2.estimate.evaluations == a.estimate.evaluations);
    CHECK(r2.estimate.probability == a.estimate.probability);
    CHECK(r2.failure_rows == a.failure_rows);
    bool contiguous = false;
    CHECK(Rows(r2.db_path, &contiguous) == rows);
    CHECK(contiguous);
    CHECK(record(r2.json_path) == json);
    CHECK(ResultStore::Open(r2.db_path, true)->IsComplete());

    // Options that change the estimate's path are refused, naming what differs.
    EstimateOptions other = options(cut, 2);
    other.run.resume = true;
    other.settings.seed = 4;
    CHECK_THROWS_WITH(RunEstimate(c, other), Catch::Contains("cannot resume") && Catch::Contains("estimate_options"));
    other = options(cut, 2);
    other.run.resume = true;
    other.settings.per_level = 50;
    CHECK_THROWS_WITH(RunEstimate(c, other), Catch::Contains("cannot resume"));
  }
}
#endif
