// include/gaitproof/gaitproof.h's results side: every field of an export line in the API's
// outcome, sampled runs stored by index, databases read back, replays with their trace, and a
// formula's robustness over a trace.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/engine_test_util.h"  // ScratchDir
#include "engine/session.h"
#include "gaitproof/gaitproof.h"
#include "store/store.h"

namespace gp = gaitproof::api;

namespace {
std::string Smoke() { return std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml"; }

std::size_t ColumnOf(const gp::Trace& t, const std::string& name) {
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (t.columns[c] == name) return c;
  FAIL("no column " << name);
  return 0;
}
}  // namespace

TEST_CASE("RunSampled into a database stores the rows gaitproof run stores, and ReadEpisodes gives them back") {
  const auto dir = gaitproof::testing::ScratchDir("api_sampled_store");
  const std::string db = (dir / "sampled.db").string();
  gp::Session s = gp::Session::Load(Smoke(), {});
  const std::vector<gp::EpisodeOutcome> a = s.RunSampled({3, 1}, db);
  const std::vector<gp::EpisodeOutcome> b = s.RunSampled({0}, db);
  CHECK_THROWS_WITH(s.RunSampled({1}, db), Catch::Contains("episode 1 is already stored"));
  CHECK_THROWS_AS(s.RunSampled({-1}, db), gp::InputError);

  const gp::Manifest m = gp::ReadManifest(db);
  CHECK(m.campaign_name == "smoke-lipm");
  CHECK(m.kind == "sampled");
  CHECK(m.stored == 3);
  CHECK_FALSE(m.complete);
  CHECK(m.campaign_json.front() == '{');

  // Every field the export writes is in the API's outcome, equal to the engine's record.
  gaitproof::ScenarioSession engine = gaitproof::ScenarioSession::Load(Smoke());
  const std::vector<gaitproof::EpisodeResult> e = engine.RunSampled({0, 1, 3});
  const std::vector<gp::EpisodeOutcome> read = gp::ReadEpisodes(db);
  REQUIRE(read.size() == 3);
  for (std::size_t i = 0; i < read.size(); ++i) {
    const gp::EpisodeOutcome& r = read[i];
    CHECK(r.index == e[i].index);
    CHECK(r.seed == e[i].seed);
    CHECK(r.terminated_early == e[i].terminated_early);
    CHECK(r.drawn == e[i].params.drawn);
    REQUIRE(r.pushes.size() == e[i].params.pushes.size());
    for (std::size_t k = 0; k < r.pushes.size(); ++k) {
      CHECK(r.pushes[k].force_N.y == e[i].params.pushes[k].force_N[1]);
      CHECK(r.pushes[k].t_s == e[i].params.pushes[k].t_s);
      CHECK(r.pushes[k].support == e[i].params.pushes[k].support);
    }
    REQUIRE(r.faults.size() == e[i].params.faults.size());
    CHECK(r.faults[0].channel == e[i].params.faults[0].channel);
    CHECK(r.faults[0].max_abs_effect == e[i].params.faults[0].max_abs_effect);
    CHECK(r.figures.measured == e[i].figures.measured);
    CHECK(r.figures.rhs_evaluations == e[i].figures.rhs_evaluations);
    CHECK(r.figures.com_displacement_y_W_m == e[i].figures.com_displacement_W_m[1]);
    REQUIRE(r.verdicts.size() == e[i].verdicts.size());
    for (std::size_t k = 0; k < r.verdicts.size(); ++k) {
      CHECK(r.verdicts[k].monitor == e[i].verdicts[k].monitor);
      CHECK(r.verdicts[k].n_samples == e[i].verdicts[k].n_samples);
      CHECK(r.verdicts[k].char_scale == e[i].verdicts[k].char_scale);
    }
  }
  CHECK(a[0].index == 3);
  CHECK(b[0].index == 0);
}

TEST_CASE("RunSampled refuses a database of another campaign or of chosen episodes") {
  const auto dir = gaitproof::testing::ScratchDir("api_sampled_refuse");
  const std::string chosen = (dir / "chosen.db").string();
  gp::SessionOptions o;
  o.db_path = chosen;
  gp::Session writer = gp::Session::Load(Smoke(), o);
  writer.Run({writer.EmptyScenario()});
  gp::Session s = gp::Session::Load(Smoke());
  CHECK_THROWS_WITH(s.RunSampled({0}, chosen), Catch::Contains("holds chosen episodes"));
  CHECK_THROWS_AS(gp::ReadManifest((dir / "none.db").string()), gp::InputError);
  CHECK_THROWS_AS(gp::ReadEpisodes((dir / "none.db").string()), gp::InputError);
}

TEST_CASE("A chosen episode read back carries its origin and scenario, and replays with its trace") {
  const auto dir = gaitproof::testing::ScratchDir("api_replay");
  gp::SessionOptions o;
  o.db_path = (dir / "chosen.db").string();
  o.label = "test:replay";
  gp::Session s = gp::Session::Load(Smoke(), o);
  gp::Scenario sc = s.EmptyScenario();
  sc.faults[0].pushes = {gp::PushOccurrence::AtStepPhase(7, 0.25, {0.0, 9.0, 0.0}, 0.05, gp::PushProfile::kHalfSine)};
  const std::vector<gp::EpisodeOutcome> ran = s.Run({sc});
  const std::vector<gp::EpisodeOutcome> read = gp::ReadEpisodes(o.db_path);
  REQUIRE(read.size() == 1);
  REQUIRE(read[0].origin);
  CHECK(read[0].origin->kind == "test:replay");
  REQUIRE(read[0].scenario);
  REQUIRE(read[0].scenario->faults[0].pushes.size() == 1);
  const gp::PushOccurrence& p = read[0].scenario->faults[0].pushes[0];
  CHECK(p.timing == gp::PushTiming::kAtStepPhase);
  CHECK(p.step == 7);
  CHECK(p.profile == gp::PushProfile::kHalfSine);

  const gp::Replay r = gp::ReplayEpisode(o.db_path, 0);
  CHECK(r.reproduces);
  CHECK(r.replayed.fell == ran[0].fell);
  CHECK(r.stored.steps == ran[0].steps);
  REQUIRE(r.trace.columns.size() == r.trace.values.size());
  const std::size_t t = ColumnOf(r.trace, "t");
  const std::size_t push_y = ColumnOf(r.trace, "push_y_N");
  REQUIRE(r.trace.values[t].size() > 100);
  double peak = 0.0;
  for (double v : r.trace.values[push_y]) peak = std::max(peak, v);
  CHECK(peak > 0.0);
  CHECK(peak <= 9.0);
  CHECK_THROWS_AS(gp::ReplayEpisode(o.db_path, 5), gp::InputError);
}

TEST_CASE("StlCheck gives a formula's robustness over a trace and refuses bad formulas and traces") {
  gp::Trace trace;
  trace.columns = {"t", "x"};
  trace.values = {{0.0, 0.1, 0.2, 0.3, 0.4}, {1.0, 0.5, -0.25, 0.75, 2.0}};
  const gp::StlResult a = gp::StlCheck(trace, "always (x > 0)");
  CHECK(a.over_always_body);
  CHECK(a.robustness == Approx(-0.25));
  CHECK_FALSE(a.passed);
  REQUIRE(a.first_violation_s);
  CHECK(*a.first_violation_s == Approx(0.2));
  REQUIRE(a.series.size() == 5);
  CHECK(a.series[0] == Approx(1.0));
  CHECK(a.samples == 5);
  CHECK(a.period_s == Approx(0.1));
  const gp::StlResult b = gp::StlCheck(trace, "eventually (x > 1.5)");
  CHECK(b.passed);
  CHECK(b.robustness == Approx(0.5));

  CHECK_THROWS_WITH(gp::StlCheck(trace, "always (y > 0)"), Catch::Contains("always (y > 0)"));
  gp::Trace no_time{{"x"}, {{1.0, 2.0}}};
  CHECK_THROWS_WITH(gp::StlCheck(no_time, "x > 0", "mine.csv"), Catch::Contains("mine.csv: expected a time column"));
  gp::Trace ragged{{"t", "x"}, {{0.0, 0.1}, {1.0}}};
  CHECK_THROWS_AS(gp::StlCheck(ragged, "x > 0"), gp::InputError);
  CHECK_THROWS_AS(gp::ReadTrace("/nonexistent/trace.csv"), gp::InputError);
}
