// The trigger schedule (engine/trigger_schedule.h): each trigger form fires when its
// documented condition says, once per firing, and the pushes it gives reach the plant.
#include <catch2/catch.hpp>

#include "engine/loop_pieces_util.h"
#include "engine/scenario.h"
#include "engine/trigger_schedule.h"

using namespace gaitproof;
using gaitproof::testing::MadeUpGait;
using gaitproof::testing::PieceCampaign;
using gaitproof::testing::RecordingPlant;

namespace {

/// Runs the schedule of fault 0 of `c` over the whole episode on a made-up gait.
struct Driven {
  RecordingPlant plant;
  ControllerStep step;
  TriggerSchedule schedule;
  Scenario realised;
};

void Drive(const Campaign& c, Driven& d) {
  SampledFaults source(c, 0);
  d.realised.faults.resize(c.faults.size());
  const MadeUpGait gait{c.robot.spec.gait.step_time_s};
  d.step.Reset(gait.FeedbackAt(0.0));
  d.schedule.Start(c, source, std::vector<bool>(c.faults.size(), true), d.realised);
  const double dt = c.controller.period_s;
  const auto n = static_cast<std::int64_t>(std::llround(c.duration_s / dt));
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    d.plant.truth = gait.TruthAt(t);
    const Feedback fb = gait.FeedbackAt(t);
    const bool exchanged = d.step.Observe(t, fb, d.plant.truth);
    d.schedule.Tick(t, fb, exchanged, d.plant.truth, d.step, d.plant);
  }
}

std::string PushFault(const std::string& trigger) {
  return "faults:\n  - {channel: push.com, trigger: " + trigger + ", force_N: {x: 5, y: -2, z: 0}, pulse_s: 0.05}\n";
}

}  // namespace

TEST_CASE("An at_s trigger fires once, at its exact time, inside the tick that contains it") {
  const Campaign c = PieceCampaign("at_s", PushFault("{at_s: 1.003}"));
  Driven d;
  Drive(c, d);
  REQUIRE(d.schedule.records().size() == 1);
  CHECK(d.schedule.records()[0].t_s == 1.003);
  REQUIRE(d.plant.pushes.size() == 1);
  CHECK(d.plant.pushes[0].t_start_s == 1.003);
  CHECK(d.plant.pushes[0].force_W.x() == 5.0);
  CHECK(d.realised.faults[0].pushes.size() == 1);
  REQUIRE(d.schedule.evidence()[0].t_first_s);
  CHECK(*d.schedule.evidence()[0].t_first_s == 1.003);
}

TEST_CASE("every: step fires at each of the controller's exchanges from from_s until until_s") {
  const Campaign c = PieceCampaign("every_step", PushFault("{every: step, from_s: 1.0, until_s: 3.0}"));
  Driven d;
  Drive(c, d);
  const double T = c.robot.spec.gait.step_time_s;
  std::vector<std::int64_t> expected;
  for (std::int64_t s = 1; static_cast<double>(s) * T < 3.0; ++s)
    if (static_cast<double>(s) * T + 0.5 * c.controller.period_s >= 1.0) expected.push_back(s);
  REQUIRE(!expected.empty());
  REQUIRE(d.schedule.records().size() == expected.size());
  for (std::size_t j = 0; j < expected.size(); ++j) {
    CHECK(d.schedule.records()[j].step == expected[j]);
    CHECK(d.schedule.records()[j].plant_agrees);
    CHECK(d.schedule.records()[j].phase == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("every: gait_cycle fires only at the exchanges onto the right foot") {
  const Campaign c = PieceCampaign("every_cycle", PushFault("{every: gait_cycle, from_s: 0.1}"));
  Driven d;
  Drive(c, d);
  REQUIRE(d.schedule.records().size() >= 2);
  for (const FiredPush& r : d.schedule.records()) {
    CHECK(r.support == Side::kRight);
    CHECK(r.step % 2 == 0);
  }
}

TEST_CASE("every: period fires every period_s from from_s, and not from until_s on") {
  const Campaign c = PieceCampaign("every_period", PushFault("{every: period, period_s: 0.5, from_s: 1.0, until_s: 2.6}"));
  Driven d;
  Drive(c, d);
  REQUIRE(d.schedule.records().size() == 4);
  double next = 1.0;
  for (const FiredPush& r : d.schedule.records()) {
    CHECK(r.t_s == Approx(next).margin(1e-12));
    next += 0.5;
  }
}

TEST_CASE("A gait-state trigger fires once on entering its condition, not while it holds") {
  const Campaign c = PieceCampaign("gait_state", PushFault("{step: 3, phase: [0.25, 1]}"));
  Driven d;
  Drive(c, d);
  REQUIRE(d.schedule.records().size() == 1);
  const FiredPush& r = d.schedule.records()[0];
  CHECK(r.step == 3);
  CHECK(r.phase >= 0.25);
  CHECK(r.phase < 0.25 + c.controller.period_s / c.robot.spec.gait.step_time_s + 1e-9);
}

TEST_CASE("The pushes in effect are summed for the trace and flagged for the monitors") {
  const Campaign c = PieceCampaign("active", PushFault("{at_s: 1.003}"));
  Driven d;
  Drive(c, d);
  const double dt = c.controller.period_s;
  CHECK(d.schedule.ForceAt(1.0).norm() == 0.0);
  CHECK(d.schedule.ForceAt(1.01).x() == 5.0);
  CHECK(d.schedule.ForceAt(1.01).y() == -2.0);
  CHECK(d.schedule.ForceAt(1.053).norm() == 0.0);
  CHECK(d.schedule.ActiveDuring(1.0, dt));        // starts inside the tick
  CHECK(d.schedule.ActiveDuring(1.05, dt));       // ends inside it
  CHECK(!d.schedule.ActiveDuring(1.06, dt));
  CHECK(!d.schedule.ActiveDuring(0.9, dt));
}

TEST_CASE("The controller's step starts at the plant's exchange while they agree, else at the controller's") {
  ControllerStep step;
  Feedback fb;
  fb.step_count = 0;
  step.Reset(fb);
  Truth tr;
  tr.t_s = 0.5;
  tr.step_count = 0;
  tr.t_since_exchange_s = 0.5;
  CHECK(!step.Observe(0.5, fb, tr));
  CHECK(step.StepStart(tr) == 0.0);
  // The controller exchanges at 0.8 while the plant's contact still lags.
  fb.step_count = 1;
  fb.support = Side::kLeft;
  tr.t_s = 0.8;
  tr.t_since_exchange_s = 0.8;
  CHECK(step.Observe(0.8, fb, tr));
  CHECK(step.step() == 1);
  CHECK(step.support() == Side::kLeft);
  CHECK(step.StepStart(tr) == 0.8);
  // The plant catches up at 0.83: its own exchange time counts again.
  tr.t_s = 0.85;
  tr.step_count = 1;
  tr.t_since_exchange_s = 0.02;
  CHECK(!step.Observe(0.85, fb, tr));
  CHECK(step.StepStart(tr) == Approx(0.83));
  REQUIRE(step.exchange_times().size() == 1);
  CHECK(step.exchange_times()[0] == 0.0);  // the plant had not exchanged yet at 0.8
}
