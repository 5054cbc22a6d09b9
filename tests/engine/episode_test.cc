#include <catch2/catch.hpp>

#include "store/record_codec.h"
#include "monitors/stl_signals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;
using gaitproof::testing::WriteCampaign;

namespace {

Campaign OnePush(const std::string& name, double fx, double fy, double at_s) {
  const auto dir = ScratchDir(name);
  const std::string body =
      "name: " + name + "\nplant: lipm\ngait:\n  - {until_s: 8.0, vx_mps: 0.0625}\nduration_s: 8.0\n"
      "episodes: 1\nseed: 1\nfaults:\n  - {channel: push.com, trigger: {at_s: " + std::to_string(at_s) +
      "}, force_N: {x: " + std::to_string(fx) + ", y: " + std::to_string(fy) + ", z: 0}, pulse_s: 0.05}\n";
  return LoadCampaign(WriteCampaign(dir, "c.yaml", body));
}

const Verdict& VerdictOf(const EpisodeResult& r, const std::string& monitor) {
  for (const auto& v : r.verdicts)
    if (v.monitor == monitor) return v;
  FAIL("no verdict for " << monitor);
  return r.verdicts.front();
}

}  // namespace

TEST_CASE("Undisturbed walking passes every requirement and keeps the nominal step time") {
  const Campaign c = OnePush("undisturbed", 0.0, 0.0, 1.0);
  EpisodeRunner runner(c);
  const EpisodeResult r = runner.Run(0);
  CHECK(r.status == EpisodeStatus::kOk);
  CHECK_FALSE(r.fell);
  CHECK_FALSE(r.terminated_early);
  CHECK(r.sim_time_s == Approx(8.0));
  CHECK(r.steps == 10);  // one exchange every 0.8 s
  CHECK(r.figures.mean_step_time_s.value_or(0.0) == Approx(0.8).margin(1e-6));
  CHECK(r.figures.mean_speed_mps == Approx(0.0625).epsilon(0.01));
  for (const auto& v : r.verdicts) {
    INFO(v.requirement_id << " worst " << v.worst_margin << " " << v.reason);
    CHECK(v.passed);
  }
}

TEST_CASE("A recoverable push is recovered, an unrecoverable one is a fall, not a crash") {
  // Outward lateral push (+y during right support, at the start of a step) of 5 N for 50 ms.
  {
    const Campaign c = OnePush("recoverable", 0.0, 5.0, 1.6);
    EpisodeRunner runner(c);
    const EpisodeResult r = runner.Run(0);
    CHECK(r.status == EpisodeStatus::kOk);
    CHECK_FALSE(r.fell);
    REQUIRE(ParamsToJson(r.params)["pushes"].size() == 1);
    CHECK(ParamsToJson(r.params)["pushes"][0]["t_s"].get<double>() == Approx(1.6));
    CHECK(ParamsToJson(r.params)["pushes"][0]["impulse_Ns"].get<double>() == Approx(0.25));
  }
  // Inward lateral push, large: the COM crosses over the stance foot.
  {
    const Campaign c = OnePush("unrecoverable", 0.0, -40.0, 1.9);
    EpisodeRunner runner(c);
    const EpisodeResult r = runner.Run(0);
    CHECK(r.status == EpisodeStatus::kOk);
    CHECK(r.fell);
    CHECK(r.terminated_early);
    REQUIRE(r.t_fall_s.has_value());
    CHECK(*r.t_fall_s > 1.9);
    CHECK(*r.t_fall_s < 4.0);
    CHECK_FALSE(VerdictOf(r, "fall").passed);
    CHECK_FALSE(VerdictOf(r, "capture_point_bounded").passed);
    // A fall is not a solver failure.
    CHECK(VerdictOf(r, "solver_health").passed);
  }
}

TEST_CASE("Gait-cycle pushes start at the beginning of every second step from from_s") {
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/paper_lipm.yaml");
  EpisodeRunner runner(c);
  // Find an episode that survives, so that every cycle's push is applied.
  for (std::int64_t i = 0; i < 20; ++i) {
    const EpisodeResult r = runner.Run(i);
    if (r.fell) continue;
    const nlohmann::json pushes = ParamsToJson(r.params)["pushes"];
    REQUIRE(pushes.size() == 10);  // 4.8, 6.4, ..., 19.2 s
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      // Step times vary after pushes, so a cycle starts near, not exactly at, 4.8 + 1.6 k.
      CHECK(pushes[k]["support"] == "right");
      CHECK(pushes[k]["step"].get<std::int64_t>() % 2 == 0);
      CHECK(pushes[k]["phase"].get<double>() < 0.011);  // within one 8 ms tick of the exchange
      for (int a = 0; a < 3; ++a) {
        const double f = pushes[k]["force_N"][a].get<double>();
        CHECK(std::abs(f) <= 10.0);
      }
    }
    CHECK(pushes[0]["t_s"].get<double>() == Approx(4.8).margin(0.009));
    return;
  }
  FAIL("no surviving episode among the first 20");
}

TEST_CASE("An episode is a pure function of its index") {
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  EpisodeRunner a(c), b(c);
  const EpisodeResult r5 = a.Run(5);
  (void)a.Run(2);
  Trace trace;
  const EpisodeResult again = a.Run(5, &trace);
  const EpisodeResult other = b.Run(5);
  CHECK(ResultToJson(r5) == ResultToJson(again));
  CHECK(ResultToJson(r5) == ResultToJson(other));
  CHECK(ResultToJson(r5) != ResultToJson(a.Run(6)));
  REQUIRE(trace.columns.size() >= TraceColumns().size());
  CHECK(std::equal(TraceColumns().begin(), TraceColumns().end(), trace.columns.begin()));
  CHECK(trace.columns[TraceColumns().size() + c.requirements.set.requirements.size() - 1] ==
        MarginColumn(c.requirements.set.requirements.back().id));
  CHECK(trace.columns.back() == SceneColumnSpecs().back().name);  // the LIPM adds no columns of its own
  CHECK(static_cast<double>(trace.rows.size()) == Approx(r5.sim_time_s / c.controller.period_s));
}

TEST_CASE("The trace carries each monitor's margin per tick, its minimum is the verdict's worst") {
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  EpisodeRunner runner(c);
  const double dt = c.controller.period_s;
  int violated = 0, recovered = 0;
  for (std::int64_t i = 0; i < 8; ++i) {
    Trace trace;
    const EpisodeResult r = runner.Run(i, &trace);
    REQUIRE(trace.columns.size() ==
            TraceColumns().size() + c.requirements.set.requirements.size() + StlSignals().size() +
                kTraceSceneColumns);
    REQUIRE(r.verdicts.size() == c.requirements.set.requirements.size());
    const std::vector<double> t = trace.Values("t");
    for (const Verdict& v : r.verdicts) {
      const std::vector<double> m = trace.Values(MarginColumn(v.requirement_id));
      double worst = std::numeric_limits<double>::infinity();
      long defined = 0;
      std::optional<double> first_negative;
      for (std::size_t k = 0; k < m.size(); ++k) {
        if (std::isnan(m[k])) continue;
        ++defined;
        worst = std::min(worst, m[k]);
        if (m[k] < 0.0 && !first_negative) first_negative = t[k] + dt;  // observed at the tick's end
        if (k > 0 && m[k] > m[k - 1]) ++recovered;
      }
      CHECK(defined == v.n_samples);
      if (defined > 0) CHECK(worst == v.worst_margin);
      CHECK(first_negative.has_value() == v.first_violation_s.has_value());
      if (first_negative && v.first_violation_s) {
        CHECK(*first_negative == Approx(*v.first_violation_s).margin(1e-9));
        ++violated;
      }
    }
  }
  CHECK(violated > 0);  // the smoke campaign's pushes make some monitor fail in these episodes
  CHECK(recovered > 0);  // the column is the sample's margin, not the running worst
}
