// solver_health (docs/monitors.md §3.4): latched failure with reason = SolverStatusName.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/robot_spec.h"
#include "monitors/solver_health.h"
#include "truth_builders.h"

using namespace gaitproof;
using test::NominalTruth;

namespace {
Requirement SolverRequirement() {
  Requirement r;
  r.id = "SOLVER-01";
  r.monitor = "solver_health";
  return r;
}
}  // namespace

TEST_CASE("Healthy solver passes with margin +1") {
  SolverHealthMonitor m(SolverRequirement(), RobotSpec{});
  for (int k = 0; k < 5; ++k) m.Observe(NominalTruth(0.01 * k), StepCommand{}, 0.01);
  const Verdict v = m.GetVerdict();
  CHECK(v.passed);
  CHECK(v.worst_margin == 1.0);
  CHECK(v.reason.empty());
  CHECK(v.requirement_id == "SOLVER-01");
  CHECK(v.monitor == "solver_health");
}

TEST_CASE("A solver failure latches with its status name, even if the solver recovers") {
  SolverHealthMonitor m(SolverRequirement(), RobotSpec{});
  for (int k = 0; k < 8; ++k) {
    Truth tr = NominalTruth(0.01 * k);
    if (k == 3) tr.solver = SolverStatus::kFailure;
    if (k == 5) tr.solver = SolverStatus::kNonFinite;
    m.Observe(tr, StepCommand{}, 0.01);
  }
  const Verdict v = m.GetVerdict();
  CHECK_FALSE(v.passed);
  CHECK(m.failed());
  CHECK(v.reason == "solver_failure");
  REQUIRE(v.first_violation_s.has_value());
  CHECK(*v.first_violation_s == Approx(0.03));
  CHECK(v.violation_duration_s == Approx(0.02));
  CHECK(v.worst_margin == -1.0);
}

TEST_CASE("A non-finite Truth state fails solver health even when the plant says ok") {
  SolverHealthMonitor m(SolverRequirement(), RobotSpec{});
  Truth tr = NominalTruth(0.0);
  tr.com_W.z() = std::numeric_limits<double>::infinity();
  m.Observe(tr, StepCommand{}, 0.01);
  CHECK_FALSE(m.GetVerdict().passed);
  CHECK(m.GetVerdict().reason == "non_finite");
}
