// The result builder (engine/result_builder.h): the status, the fall and early stop, one
// evidence entry per fault and the figures come from what the episode's pieces saw; a timed
// out episode keeps nothing of its partial run.
#include <catch2/catch.hpp>

#include "engine/loop_pieces_util.h"
#include "engine/monitor_bank.h"
#include "engine/plants.h"
#include "engine/result_builder.h"
#include "engine/seam_faults.h"
#include "engine/trigger_schedule.h"
#include "store/record_codec.h"

using namespace gaitproof;
using gaitproof::testing::PieceCampaign;

namespace {

/// The pieces of an episode of `c` that has not ticked, on a fresh plant.
struct Pieces {
  explicit Pieces(const Campaign& c)
      : plant(MakePlant(c)), bank(c.requirements.set, c.robot.spec, c.controller.period_s), source(c, 0) {
    bank.Start();
    facts.index = 4;
    facts.origin = EpisodeOrigin::Sampled(4);
    facts.realised.faults.resize(c.faults.size());
    facts.present.assign(c.faults.size(), false);
    facts.plant_faults.assign(c.faults.size(), std::nullopt);
    facts.plant_slot.assign(c.faults.size(), 0);
    pushes.Start(c, source, facts.present, facts.realised);
    seams.Start(c.robot.spec.gait.step_time_s);
  }
  std::unique_ptr<Plant> plant;
  MonitorBank bank;
  SampledFaults source;
  EpisodeFacts facts;
  ControllerStep step;
  TriggerSchedule pushes;
  SeamFaults seams;
};

}  // namespace

TEST_CASE("The status and the early stop follow how the tick loop ended") {
  const Campaign c = PieceCampaign("builder_status", "");
  const auto n_ticks = static_cast<std::int64_t>(std::llround(c.duration_s / c.controller.period_s));
  Pieces p(c);
  p.facts.ticks = n_ticks;
  p.facts.end = EpisodeEnd::kRan;
  EpisodeResult ran = BuildResult(c, p.facts, p.bank, p.pushes, p.step, p.seams, *p.plant);
  CHECK(ran.status == EpisodeStatus::kOk);
  CHECK(!ran.terminated_early);
  CHECK(ran.index == 4);
  CHECK(ran.seed == c.seed);
  CHECK(ran.sim_time_s == static_cast<double>(n_ticks) * c.controller.period_s);
  CHECK(ran.verdicts.size() == c.requirements.set.requirements.size());
  CHECK(!ran.figures.error);
  CHECK(!ParamsToJson(ran.params).contains("faults"));  // a campaign without faults has no evidence

  p.facts.ticks = 10;
  p.facts.end = EpisodeEnd::kTerminal;
  CHECK(BuildResult(c, p.facts, p.bank, p.pushes, p.step, p.seams, *p.plant).terminated_early);

  p.facts.end = EpisodeEnd::kSolverFailure;
  p.facts.error = "non-finite plant state";
  EpisodeResult failed = BuildResult(c, p.facts, p.bank, p.pushes, p.step, p.seams, *p.plant);
  CHECK(failed.status == EpisodeStatus::kSolverFailure);
  CHECK(failed.terminated_early);
  CHECK(failed.figures.error == std::optional<std::string>("non-finite plant state"));
}

TEST_CASE("Every fault of the campaign has an evidence entry, present or not") {
  const Campaign c = PieceCampaign(
      "builder_evidence",
      "faults:\n"
      "  - {channel: push.com, trigger: {at_s: 1}, force_N: {x: 5, y: 0, z: 0}}\n"
      "  - {channel: command.zmp, type: bias, offset: 0.01, trigger: {from_s: 1}, probability: 0.5}\n");
  Pieces p(c);
  p.facts.end = EpisodeEnd::kRan;
  const EpisodeResult r = BuildResult(c, p.facts, p.bank, p.pushes, p.step, p.seams, *p.plant);
  const nlohmann::json params = ParamsToJson(r.params);
  REQUIRE(params["faults"].size() == 2);
  CHECK(params["faults"][0]["type"] == "push");
  CHECK(params["faults"][1]["type"] == "bias");
  CHECK(params["faults"][1]["channel"] == "command.zmp");
  for (const auto& e : params["faults"]) {
    CHECK(e["present"] == false);
    CHECK(e["t_active_s"].is_null());
  }
  CHECK(params["pushes"].empty());
}

TEST_CASE("A timed-out episode keeps nothing of its partial run") {
  const Campaign c = PieceCampaign("builder_timeout", "episode_timeout_s: 0.5\n");
  EpisodeFacts facts;
  facts.index = 9;
  facts.origin = EpisodeOrigin::Sampled(9);
  facts.ticks = 123;
  facts.end = EpisodeEnd::kTimeout;
  const EpisodeResult r = TimeoutResult(c, facts);
  CHECK(r.status == EpisodeStatus::kTimeout);
  CHECK(r.index == 9);
  CHECK(r.origin == facts.origin);
  CHECK(r.verdicts.empty());
  CHECK(r.sim_time_s == 0.0);
  CHECK(r.steps == 0);
  const nlohmann::json figures = FiguresToJson(r.figures);
  REQUIRE(figures.size() == 1);
  CHECK(figures["error"].get<std::string>().find("episode_timeout_s = 0.5") != std::string::npos);
}
