// compare's margin gate: paired worst margins lower tonight (Wilcoxon one-sided, Holm over the
// requirements) by at least the effect threshold are a regression even when no failure rate
// moves; an unchanged run is not; a regression confined to a few episodes (median change 0) is
// caught by the mean; compare.json says which gate caught it.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "report/compare.h"
#include "report/test_fixtures.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {
constexpr std::int64_t kEpisodes = 200;
bool BaseFalls(std::int64_t i) { return i % 40 >= 36; }
bool Never(std::int64_t) { return false; }
}  // namespace

TEST_CASE("compare margin gate: an unchanged run passes and lower margins at equal failure rates are caught") {
  const std::string base = BuildDb(FreshDir("gate_base"), kEpisodes, 9, BaseFalls, Never);
  const Comparison same = Compare(LoadBaseline(base), AnalyzeDatabase(base), 0.05);
  CHECK_FALSE(same.margin_regression);
  CHECK_FALSE(same.regression);
  for (const auto& r : same.rows) CHECK(r.margin_effect == 0.0);

  // ZMP-01 passes everywhere on both sides; 1 mm less margin in 3 of every 4 episodes.
  const std::string lower = BuildDb(FreshDir("gate_lower"), kEpisodes, 9, BaseFalls, Never, nullptr, [](EpisodeResult* r) {
    if (r->index % 4 != 3) r->verdicts[0].worst_margin -= 0.001;
  });
  const Comparison c = Compare(LoadBaseline(base), AnalyzeDatabase(lower), 0.05);
  REQUIRE(c.rows[0].label == "ZMP-01");
  CHECK_FALSE(c.rate_regression);
  CHECK(c.rows[0].margin_regression);
  CHECK(c.rows[0].margin_effect > 0.0);
  CHECK(c.margin_regression);
  CHECK(c.regression);
  CHECK_FALSE(c.rows[1].margin_regression);  // FALL-01 did not move
  // The threshold: an effect below it is reported, not flagged.
  const Comparison high = Compare(LoadBaseline(base), AnalyzeDatabase(lower), 0.05, 1.0e6);
  CHECK_FALSE(high.margin_regression);
  CHECK_FALSE(high.regression);
  // Higher margins are no regression.
  const std::string higher = BuildDb(FreshDir("gate_higher"), kEpisodes, 9, BaseFalls, Never, nullptr, [](EpisodeResult* r) {
    r->verdicts[0].worst_margin += 0.001;
  });
  CHECK_FALSE(Compare(LoadBaseline(base), AnalyzeDatabase(higher), 0.05).margin_regression);
  CHECK_THROWS_AS(Compare(LoadBaseline(base), AnalyzeDatabase(base), 0.05, -1.0), InputError);
}

TEST_CASE("compare margin gate: a regression in a few episodes leaves the median at 0 and is caught by the mean") {
  const std::string base = BuildDb(FreshDir("gate_sparse_base"), kEpisodes, 9, BaseFalls, Never);
  const std::string sparse = BuildDb(FreshDir("gate_sparse"), kEpisodes, 9, BaseFalls, Never, nullptr, [](EpisodeResult* r) {
    if (r->index % 10 == 0) r->verdicts[0].worst_margin -= 0.004;  // 20 of 200 episodes
  });
  const Comparison c = Compare(LoadBaseline(base), AnalyzeDatabase(sparse), 0.05);
  REQUIRE(c.rows[0].margin_shift);
  CHECK(c.rows[0].margin_shift->median_change == 0.0);
  CHECK(c.rows[0].margin_shift->mean_change == Approx(-0.0004));
  CHECK(c.rows[0].margin_regression);
  // compare.json names the gate.
  const std::string out = FreshDir("gate_sparse_out");
  std::ostringstream log;
  CHECK(RunCompare({base, sparse, 0.05, out}, log) == 1);
  std::ifstream in(fs::path(out) / "compare.json");
  REQUIRE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["format"] == "gaitproof-compare-1");
  CHECK(j["gates"]["margin"] == true);
  CHECK(j["gates"]["failure_rate"] == false);
  CHECK(j["regression"] == true);
  CHECK(j["changed_keys"].empty());
}
