// src/control/controller.cc (MakeController), the stateful wrappers and the open-loop law.
#include <catch2/catch.hpp>

#include <cmath>

#include "control/capture_step.h"
#include "control/control_test_util.h"
#include "control/controller.h"
#include "control/open_loop.h"
#include "core/error.h"

using namespace gaitproof;
using namespace gaitproof::control;
using namespace gaitproof::control::testing;

TEST_CASE("MakeController builds both kinds and refuses unknown ones", "[controller]") {
  ControllerOptions o;
  CHECK(MakeController(o, DefaultSpec())->Name() == "capture_step");
  o.kind = "open_loop";
  CHECK(MakeController(o, DefaultSpec())->Name() == "open_loop");
  o.kind = "pid";
  CHECK_THROWS_AS(MakeController(o, DefaultSpec()), InputError);
  ControllerOptions bad;
  bad.period_s = 0.0;
  CHECK_THROWS_AS(MakeController(bad, DefaultSpec()), InputError);
}

TEST_CASE("NominalStart is the TV-2 state with the right foot supporting", "[controller]") {
  for (const char* kind : {"capture_step", "open_loop"}) {
    ControllerOptions o;
    o.kind = kind;
    const InitialState s = MakeController(o, DefaultSpec())->NominalStart(Cmd(0.0625, 0));
    CHECK(s.support == Side::kRight);
    CHECK(s.com_A.x() == Approx(-0.025).margin(1e-9));
    CHECK(s.com_vel_A.x() == Approx(0.156961536).margin(1e-9));
    CHECK(s.com_A.y() == Approx(0.05).margin(1e-9));
    CHECK(s.com_vel_A.y() == Approx(-0.305172796).margin(1e-9));
  }
}

TEST_CASE("Update at the nominal start gives the TV-3 command", "[controller]") {
  ControllerOptions o;
  auto c = MakeController(o, DefaultSpec());
  const InitialState s = c->NominalStart(Cmd(0.0625, 0));
  Feedback fb;
  fb.com_A = s.com_A;
  fb.com_vel_A = s.com_vel_A;
  c->Reset(fb, Cmd(0.0625, 0));
  const StepCommand cmd = c->Update(fb, Cmd(0.0625, 0));
  CHECK(cmd.support == Side::kRight);
  CHECK(cmd.time_to_touchdown_s == Approx(0.8).margin(kTvTol));
  CHECK(cmd.step_A.x() == Approx(0.05).margin(kTvTol));
  CHECK(cmd.step_A.y() == Approx(0.1).margin(kTvTol));
  CHECK(cmd.zmp_A.norm() < kTvTol);
  CHECK(cmd.t_step_s == 0.0);
  CHECK(cmd.nominal_remaining_s == Approx(0.8).margin(1e-12));
  CHECK_FALSE(cmd.lateral_fall_risk);
}

TEST_CASE("StepClock: exchange detection and the exchange time", "[controller]") {
  StepClock clock;
  Feedback fb;
  clock.Reset(fb, 0.8);
  fb.t_s = 0.008;
  CHECK_FALSE(clock.Observe(fb, 0.8));
  CHECK(clock.NominalRemainingS(0.008) == Approx(0.792).margin(1e-15));
  clock.RecordCommand(0.008, 0.003);  // touchdown predicted at 0.011
  fb.t_s = 0.016;
  fb.support = Side::kLeft;
  fb.step_count = 1;
  CHECK(clock.Observe(fb, 0.9));
  CHECK(clock.support() == Side::kLeft);
  CHECK(clock.ElapsedS(0.016) == Approx(0.005).margin(1e-15));
  CHECK(clock.NominalRemainingS(0.016) == Approx(0.895).margin(1e-15));
  // A touchdown the command did not predict (the plant detected it): the feedback time.
  clock.RecordCommand(0.016, 0.5);
  fb.t_s = 0.024;
  fb.step_count = 2;  // a step count change alone is an exchange too
  CHECK(clock.Observe(fb, 0.8));
  CHECK(clock.ElapsedS(0.024) == 0.0);
}

TEST_CASE("Open-loop law: nominal plan, ankle strategy p = (1 + k)(xi - xi_ref)", "[open_loop]") {
  const ControlParams p = DefaultParams();
  const VelocityCommand v = Cmd(0.0625, 0);
  const AxisPair c0 = NominalStartState(p.gait, v, Side::kRight);
  const AnkleStrategy k1{1.0, true};
  const StepOutputs o = ComputeOpenLoop(p, k1, Input(c0, Side::kRight, 0.8, 0.0, v));
  CHECK(o.timing == TimingCase::kPlanned);
  CHECK(o.time_to_step_s == Approx(0.8).margin(1e-12));
  CHECK(o.step_A.x() == Approx(0.05).margin(1e-9));
  CHECK(o.step_A.y() == Approx(0.1).margin(1e-9));
  CHECK(o.zmp_A.norm() < 1e-9);  // ξ = ξ_ref on the nominal orbit
  CHECK_FALSE(o.lateral_fall_risk);

  // On the orbit 0.3 s later (TV-4): still ξ = ξ_ref; a CP error e gives p = (1 + k) e.
  const StepOutputs on = ComputeOpenLoop(p, k1, Input(Tv4State(), Side::kRight, 0.5, 0.3, v));
  CHECK(on.zmp_A.norm() < 1e-6);
  CHECK(on.time_to_step_s == Approx(0.5).margin(1e-12));
  AxisPair pushed = Tv4State();
  pushed.x.v += 0.02;
  pushed.y.v += 0.02;
  const double e = 0.02 / p.gait.C;
  const StepOutputs o1 = ComputeOpenLoop(p, k1, Input(pushed, Side::kRight, 0.5, 0.3, v));
  CHECK(o1.zmp_A.x() == Approx(2.0 * e).margin(1e-6));
  CHECK(o1.zmp_A.y() == Approx(2.0 * e).margin(1e-6));
  const StepOutputs o3 = ComputeOpenLoop(p, AnkleStrategy{4.0, true}, Input(pushed, Side::kRight, 0.5, 0.3, v));
  CHECK(o3.zmp_A.x() == Approx(5.0 * e).margin(1e-6));
  REQUIRE(o3.zmp_raw_A.y() == Approx(5.0 * e).margin(1e-6));
  CHECK(o3.zmp_A.y() == Approx(0.015).margin(1e-12));  // clamped to the outer edge
  // The plan does not move: same footstep and step time as undisturbed.
  CHECK(o3.step_A == on.step_A);
  CHECK(o3.time_to_step_s == on.time_to_step_s);
  // Tracking off: the ZMP stays at the ankle.
  const StepOutputs off = ComputeOpenLoop(p, AnkleStrategy{1.0, false}, Input(pushed, Side::kRight, 0.5, 0.3, v));
  CHECK(off.zmp_A.norm() == 0.0);
  // Past the planned time the step is due now.
  CHECK(ComputeOpenLoop(p, k1, Input(pushed, Side::kRight, -0.01, 0.81, v)).time_to_step_s == 0.0);
}
