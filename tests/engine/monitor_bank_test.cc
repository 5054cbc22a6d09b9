// The monitor bank (engine/monitor_bank.h): one monitor per requirement in the set's order,
// fresh for every episode, a fall ends the episode, and each margin reaches the trace row of
// the tick it belongs to, delayed ones included.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/loop_pieces_util.h"
#include "engine/monitor_bank.h"
#include "engine/trace_recorder.h"

using namespace gaitproof;
using gaitproof::testing::PieceCampaign;

namespace {

RequirementSet SetOf(const std::string& yaml) {
  RequirementSet set;
  LoadValue(ParseYamlText(yaml, "test set"), set, Range::Any());
  return set;
}

/// Standing on the right foot at the nominal height.
Truth Standing(const RobotSpec& spec, double t) {
  Truth tr;
  tr.t_s = t;
  tr.feet[0].in_contact = true;
  tr.com_W = Vec3(0.0, 0.0, spec.com_height_m);
  tr.com_height_m = spec.com_height_m;
  tr.omega0_radps = std::sqrt(spec.gravity_mps2 / spec.com_height_m);
  tr.zmp_valid = true;
  return tr;
}

}  // namespace

TEST_CASE("The bank holds one monitor per requirement, in the set's order, fresh at every Start") {
  const Campaign c = PieceCampaign("bank_order", "");
  MonitorBank bank(c.requirements.set, c.robot.spec, c.controller.period_s);
  bank.Start();
  const auto& reqs = c.requirements.set.requirements;
  REQUIRE(bank.monitors().size() == reqs.size());
  for (std::size_t i = 0; i < reqs.size(); ++i) CHECK(bank.monitors()[i]->GetVerdict().requirement_id == reqs[i].id);

  // A non-finite state is a fall: terminal, and the fall monitor's verdict fails.
  Truth broken = Standing(c.robot.spec, 0.008);
  broken.com_W.x() = std::nan("");
  CHECK(bank.Observe(broken, StepCommand{}, c.controller.period_s));
  bool fall_failed = false;
  for (const Monitor* m : bank.monitors()) fall_failed = fall_failed || (m->DetectsFall() && !m->GetVerdict().passed);
  CHECK(fall_failed);

  // The next episode's monitors know nothing of it.
  bank.Start();
  for (const Monitor* m : bank.monitors()) {
    CHECK(m->GetVerdict().n_samples == 0);
    CHECK(!m->GetVerdict().first_violation_s);
    CHECK(!m->Terminal());
  }
  CHECK(!bank.Observe(Standing(c.robot.spec, 0.008), StepCommand{}, c.controller.period_s));
}

TEST_CASE("A delayed margin is written into the row of the tick it belongs to, the last ones at Finish") {
  const Campaign c = PieceCampaign("bank_delay", "");
  const RequirementSet set = SetOf(
      "requirements:\n"
      "  - {id: FALL-01, monitor: fall}\n"
      "  - {id: EV-01, stl: \"always (eventually[0,0.016] (push_active > 0.5))\"}\n");
  const double dt = c.controller.period_s;
  MonitorBank bank(set, c.robot.spec, dt);
  bank.Start();
  REQUIRE(bank.monitors()[1]->MarginDelayTicks() == 2);
  Trace trace;
  TraceRecorder rec;
  rec.Start(&trace, set, c.robot.spec);
  const Feedback fb;
  const StepCommand cmd;
  constexpr int kTicks = 10;
  for (int k = 0; k < kTicks; ++k) {
    Truth tr = Standing(c.robot.spec, (k + 1) * dt);
    tr.push_active = k == 3;
    rec.AddRow(TraceTick(k * dt, fb, cmd, tr, Vec3::Zero()));
    CHECK(!bank.Observe(tr, cmd, dt));
    bank.RecordMargins(rec, k);
    rec.AddSignals(tr, cmd, dt);
  }
  const std::size_t fall_col = kTraceBaseColumns, ev_col = kTraceBaseColumns + 1;
  for (int k = 0; k < kTicks; ++k) CHECK(std::isfinite(trace.rows[static_cast<std::size_t>(k)][fall_col]));
  // Before Finish the last two rows wait for their window; the earlier ones are filled.
  CHECK(std::isnan(trace.rows[kTicks - 1][ev_col]));
  CHECK(std::isnan(trace.rows[kTicks - 2][ev_col]));
  CHECK(trace.rows[1][ev_col] > 0.0);  // its window [1, 3] holds the push
  CHECK(trace.rows[3][ev_col] > 0.0);
  CHECK(trace.rows[0][ev_col] < 0.0);  // [0, 2] does not
  CHECK(trace.rows[6][ev_col] < 0.0);
  bank.Finish(rec);
  for (int k = 0; k < kTicks; ++k) CHECK(std::isfinite(trace.rows[static_cast<std::size_t>(k)][ev_col]));
}
