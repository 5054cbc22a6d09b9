// src/control/capture_step: the five compensation parameters, TV-3 to TV-7 of
// docs/controller.md §11, and the §5.2 timing cases.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "control/capture_step.h"
#include "control/control_test_util.h"
#include "core/lipm.h"

using namespace gaitproof;
using namespace gaitproof::control;
using namespace gaitproof::control::testing;

namespace {

const VelocityCommand kWalk = Cmd(0.0625, 0.0);

// The TV-4 cycle (t = 0.3 s, T̆ = 0.5 s) with a velocity change added; prev = nominal outputs.
StepOutputs Tv4Cycle(double dvx, double dvy, Side side = Side::kRight) {
  const ControlParams p = DefaultParams();
  AxisPair c = Tv4State();
  if (side == Side::kLeft) c = State(c.x.x, c.x.v, -c.y.x, -c.y.v);
  c.x.v += dvx;
  c.y.v += dvy;
  const StepOutputs prev = NominalOutputs(p, kWalk, side, 0.5);
  return ComputeCaptureStep(p, Input(c, side, 0.5, 0.3, kWalk), prev);
}

}  // namespace

TEST_CASE("TV-3: controller at the nominal start", "[capture_step][tv3]") {
  const ControlParams p = DefaultParams();
  const AxisPair c0 = NominalStartState(p.gait, kWalk, Side::kRight);
  const StepOutputs prev = NominalOutputs(p, kWalk, Side::kRight, 0.8);
  const StepOutputs o = ComputeCaptureStep(p, Input(c0, Side::kRight, 0.8, 0.0, kWalk), prev);
  CHECK(o.timing == TimingCase::kNormal);
  CHECK_FALSE(o.lateral_fall_risk);
  CHECK(o.zmp_A.y() == Approx(0.0).margin(kTvTol));
  CHECK(o.time_to_step_s == Approx(0.8).margin(kTvTol));
  CHECK(o.step_A.y() == Approx(0.1).margin(kTvTol));
  CHECK(o.zmp_A.x() == Approx(0.0).margin(kTvTol));
  CHECK(o.step_A.x() == Approx(0.05).margin(kTvTol));
  CHECK(o.end_state.x.x == Approx(0.025).margin(kTvTol));
  CHECK(o.end_state.x.v == Approx(0.156962).margin(kTvTol));
  CHECK(o.end_state.y.x == Approx(0.05).margin(kTvTol));
  CHECK(o.end_state.y.v == Approx(0.305173).margin(kTvTol));
  CHECK(o.foot_from_com_A.y() == Approx(0.05).margin(kTvTol));
  CHECK(o.step_yaw_rad == 0.0);
}

TEST_CASE("TV-4: 0.3 s later on the undisturbed orbit", "[capture_step][tv4]") {
  const StepOutputs o = Tv4Cycle(0.0, 0.0);
  CHECK(o.timing == TimingCase::kNormal);
  CHECK(o.zmp_A.y() == Approx(0.0).margin(kTvTol));
  CHECK(o.time_to_step_s == Approx(0.5).margin(kTvTol));
  CHECK(o.step_A.y() == Approx(0.1).margin(kTvTol));
  CHECK(o.zmp_A.x() == Approx(0.0).margin(kTvTol));
  CHECK(o.step_A.x() == Approx(0.05).margin(kTvTol));
}

TEST_CASE("TV-5: lateral disturbances at t = 0.3 s", "[capture_step][tv5]") {
  struct Row { double dvy, zy_raw, zy, dT, Ly, zx, Lx; };
  const Row rows[] = {
      {+0.05, 0.008843, 0.008843, 0.5, 0.092058, 0.0, 0.05},
      {-0.05, -0.008843, -0.008843, 0.5, 0.107979, 0.0, 0.05},
      {+0.15, 0.026529, 0.015, 0.272984, 0.090254, -0.008601, 0.049943},
      {+0.30, 0.053058, 0.015, 0.139798, 0.105813, -0.03, 0.046222},
  };
  for (const Row& r : rows) {
    INFO("dvy = " << r.dvy);
    const StepOutputs o = Tv4Cycle(0.0, r.dvy);
    CHECK_FALSE(o.lateral_fall_risk);
    CHECK(o.zmp_raw_A.y() == Approx(r.zy_raw).margin(kTvTol));
    CHECK(o.zmp_A.y() == Approx(r.zy).margin(kTvTol));
    CHECK(o.time_to_step_s == Approx(r.dT).margin(kTvTol));
    CHECK(o.step_A.y() == Approx(r.Ly).margin(kTvTol));
    CHECK(o.zmp_A.x() == Approx(r.zx).margin(kTvTol));
    CHECK(o.step_A.x() == Approx(r.Lx).margin(kTvTol));
    // dT is the time at which the lateral pendulum about the clamped Z_y reaches s_y.
    const lipm::AxisState y0{Tv4State().y.x, Tv4State().y.v + r.dvy};
    CHECK(lipm::Propagate(y0, o.zmp_A.y(), DefaultParams().gait.C, o.time_to_step_s).x ==
          Approx(0.05).margin(1e-9));
  }
  // The +0.30 row: S9 asks for −0.032661 before the clamp.
  CHECK(Tv4Cycle(0.0, 0.30).zmp_raw_A.x() == Approx(-0.032661).margin(kTvTol));
}

TEST_CASE("TV-5: inward push of 0.15 m/s is the crossing case", "[capture_step][tv5]") {
  const ControlParams p = DefaultParams();
  AxisPair c = Tv4State();
  c.y.v -= 0.15;
  // The previous cycle's outputs are those of the undisturbed TV-4 state, with a marker in
  // the sagittal ZMP so that "held" is observable.
  StepOutputs prev = Tv4Cycle(0.0, 0.0);
  prev.zmp_A.x() = 0.004;
  prev.step_A = Vec2(0.051, 0.099);
  const StepOutputs o = ComputeCaptureStep(p, Input(c, Side::kRight, 0.5, 0.3, kWalk), prev);
  CHECK(o.timing == TimingCase::kCrossing);
  CHECK(o.lateral_fall_risk);
  CHECK(o.zmp_A.y() == Approx(-0.015).margin(1e-12));  // clamped to the inner edge
  CHECK(o.time_to_step_s == Approx(0.9).margin(1e-12));  // T_max − t_elapsed
  CHECK(o.zmp_A.x() == 0.004);
  CHECK(o.step_A.x() == 0.051);
  CHECK(o.step_A.y() == 0.099);
  // Falls in the LIPM: with the ZMP at the inner edge the CoM still crosses the ankle.
  const lipm::AxisState y_end = lipm::Propagate(c.y, o.zmp_A.y(), p.gait.C, o.time_to_step_s);
  CHECK(y_end.x < -0.1);
}

TEST_CASE("TV-5 mirror check: left support", "[capture_step][tv5]") {
  const StepOutputs o = Tv4Cycle(0.0, -0.05, Side::kLeft);
  CHECK(o.zmp_A.y() == Approx(-0.008843).margin(kTvTol));
  CHECK(o.time_to_step_s == Approx(0.5).margin(kTvTol));
  CHECK(o.step_A.y() == Approx(-0.092058).margin(kTvTol));
  CHECK(o.step_A.x() == Approx(0.05).margin(kTvTol));
  // Exactly the mirror image of the right-support +0.05 case.
  const StepOutputs r = Tv4Cycle(0.0, +0.05, Side::kRight);
  CHECK(o.zmp_A.y() == Approx(-r.zmp_A.y()).margin(1e-12));
  CHECK(o.step_A.y() == Approx(-r.step_A.y()).margin(1e-12));
  CHECK(o.time_to_step_s == Approx(r.time_to_step_s).margin(1e-12));
}

TEST_CASE("TV-6: sagittal disturbances at t = 0.3 s", "[capture_step][tv6]") {
  struct Row { double dvx, zx, Lx; };
  const Row rows[] = {{+0.05, 0.008460, 0.050054},
                      {-0.05, -0.008460, 0.049946},
                      {+0.15, 0.025380, 0.050162},
                      {-0.15, -0.025380, 0.049838}};
  for (const Row& r : rows) {
    INFO("dvx = " << r.dvx);
    const StepOutputs o = Tv4Cycle(r.dvx, 0.0);
    CHECK(o.zmp_A.x() == Approx(r.zx).margin(kTvTol));
    CHECK(o.zmp_raw_A.x() == Approx(r.zx).margin(kTvTol));  // inside the clamp
    CHECK(o.step_A.x() == Approx(r.Lx).margin(kTvTol));
    CHECK(o.time_to_step_s == Approx(0.5).margin(kTvTol));
    CHECK(o.step_A.y() == Approx(0.1).margin(kTvTol));
    CHECK(o.zmp_A.y() == Approx(0.0).margin(kTvTol));
    // S9 solved back: the capture point reaches the nominal one at dT.
    const ControlParams p = DefaultParams();
    const lipm::AxisState x0{Tv4State().x.x, Tv4State().x.v + r.dvx};
    const double xi_end = lipm::CapturePoint(lipm::Propagate(x0, o.zmp_A.x(), p.gait.C, 0.5), p.gait.C);
    const NominalGait n = ComputeNominalGait(p.gait, kWalk, Side::kRight);
    CHECK(xi_end == Approx(lipm::CapturePoint(n.exchange.x, p.gait.C)).margin(1e-9));
  }
}

TEST_CASE("TV-7: the controller uses the consistent lateral ZMP sign", "[capture_step][tv7]") {
  const ControlParams p = DefaultParams();
  const AxisPair c = State(0.0, 0.0, 0.03, -0.1);
  const StepOutputs prev = NominalOutputs(p, Cmd(0, 0), Side::kRight, 0.5);
  const StepOutputs o = ComputeCaptureStep(p, Input(c, Side::kRight, 0.5, 0.3, Cmd(0, 0)), prev);
  CHECK(o.zmp_A.y() == Approx(0.0103275).margin(1e-6));
  CHECK(o.time_to_step_s == Approx(0.5).margin(1e-9));
  CHECK(o.end_state.y.x == Approx(0.05).margin(1e-9));
}

TEST_CASE("ZMP outputs are held below T_eps", "[capture_step]") {
  const ControlParams p = DefaultParams();
  AxisPair c = Tv4State();
  c.y.v += 0.05;
  StepOutputs prev = NominalOutputs(p, kWalk, Side::kRight, 0.01);
  prev.zmp_A = Vec2(0.002, 0.003);
  // T̆ = 0.01 s < T_eps: Z_y held; dT comes out short so Z_x is held too.
  const StepOutputs o = ComputeCaptureStep(p, Input(c, Side::kRight, 0.01, 0.79, kWalk), prev);
  CHECK(o.zmp_A.y() == 0.003);
  // Negative T̆ (nominal time exceeded) also holds.
  const StepOutputs o2 = ComputeCaptureStep(p, Input(c, Side::kRight, -0.05, 0.85, kWalk), prev);
  CHECK(o2.zmp_A.y() == 0.003);
  // dT below T_eps holds Z_x: a state that is about to reach s_y.
  const NominalGait n = ComputeNominalGait(p.gait, kWalk, Side::kRight);
  const AxisPair near_exchange = State(n.exchange.x.x - 0.001, n.exchange.x.v + 0.05,
                                       n.exchange.y.x - 0.003, n.exchange.y.v);
  const StepOutputs o3 =
      ComputeCaptureStep(p, Input(near_exchange, Side::kRight, 0.01, 0.79, kWalk), prev);
  REQUIRE(o3.time_to_step_s < p.limits.t_eps_s);
  CHECK(o3.zmp_A.x() == 0.002);
  // Above T_eps the same disturbance moves Z_x.
  const StepOutputs o4 = Tv4Cycle(0.05, 0.0);
  CHECK(o4.zmp_A.x() != 0.0);
}

TEST_CASE("Step time cases: stalling, decay and the total step-time clamp", "[capture_step]") {
  const ControlParams p = DefaultParams();
  const VelocityCommand stand = Cmd(0, 0);
  const StepOutputs prev = NominalOutputs(p, stand, Side::kRight, 0.5);

  // Stalling: moving inward slowly from far outside, the apex lies beyond s_y = 0.05 even with
  // Z_y at the outer clamp: step at the apex.
  const AxisPair stall = State(0.0, 0.0, 0.09, -0.05);
  // (t_elapsed = 0.5 s, past T_min, so that the apex time is not raised by the clamp.)
  const StepOutputs s = ComputeCaptureStep(p, Input(stall, Side::kRight, 0.3, 0.5, stand), prev);
  CHECK(s.timing == TimingCase::kStalling);
  CHECK(s.zmp_A.y() == Approx(0.015).margin(1e-12));
  const auto t_apex = lipm::TimeToApex({stall.y.x - 0.015, stall.y.v}, 0.0, p.gait.C);
  REQUIRE(t_apex.has_value());
  CHECK(s.time_to_step_s == Approx(*t_apex).margin(1e-12));
  CHECK(s.end_state.y.v == Approx(0.0).margin(1e-9));

  // Decay: already past s_y and moving outward: the root is in the past.
  const AxisPair past = State(0.0, 0.0, 0.08, 0.4);
  StepOutputs prev2 = prev;
  prev2.time_to_step_s = 0.2;
  const StepOutputs d = ComputeCaptureStep(p, Input(past, Side::kRight, 0.5, 0.3, stand), prev2);
  CHECK(d.timing == TimingCase::kDecay);
  CHECK(d.time_to_step_s == Approx(0.2 - p.period_s).margin(1e-12));

  // Total step time: at t_elapsed = 0.1 s a short dT is raised to T_min − t_elapsed = 0.3 s.
  const AxisPair fast = State(0.0, 0.0, 0.03, 0.6);
  const StepOutputs f = ComputeCaptureStep(p, Input(fast, Side::kRight, 0.7, 0.1, stand), prev);
  CHECK(f.time_to_step_s == Approx(0.3).margin(1e-12));
  // And past T_max the step is due now.
  const StepOutputs late = ComputeCaptureStep(p, Input(past, Side::kRight, -0.5, 1.3, stand), prev2);
  CHECK(late.time_to_step_s == 0.0);
}

TEST_CASE("Optional sagittal CoM bound shortens the step", "[capture_step]") {
  RobotSpec spec = DefaultSpec();
  spec.limits.com_x_max_m = 0.06;
  const ControlParams p = MakeControlParams(spec, 0.008);
  AxisPair c = Tv4State();
  c.x.v += 0.3;  // would run past 0.06 m within the 0.5 s left
  const StepOutputs prev = NominalOutputs(p, kWalk, Side::kRight, 0.5);
  const StepOutputs o = ComputeCaptureStep(p, Input(c, Side::kRight, 0.5, 0.3, kWalk), prev);
  CHECK(o.timing == TimingCase::kSagittalBound);
  const auto t = lipm::TimeToLocation(c.x, 0.0, p.gait.C, 0.06);
  REQUIRE(t.has_value());
  CHECK(o.time_to_step_s == Approx(std::max(*t, p.limits.step_time_s.lo - 0.3)).margin(1e-12));
  CHECK(o.time_to_step_s < 0.5);
  // Off by default: the same state gives the normal case.
  CHECK(Tv4Cycle(0.3, 0.0).timing == TimingCase::kNormal);
}

TEST_CASE("Clamps: step width, step length, yaw", "[capture_step]") {
  const ControlParams p = DefaultParams();
  const GaitParameters& g = p.gait;
  const NominalGait n = ComputeNominalGait(g, kWalk, Side::kRight);
  // Maximum width: a large outward push asks for a step beyond the reach.
  const StepOutputs wide = Tv4Cycle(0.0, 0.6);
  REQUIRE(FootPlacement(g, Side::kRight, n.tau_s, wide.end_state).y() > p.limits.step_width_m.hi);
  CHECK(wide.step_A.y() == Approx(p.limits.step_width_m.hi).margin(1e-15));
  CHECK(wide.foot_from_com_A.y() == Approx(wide.step_A.y() - wide.end_state.y.x).margin(1e-15));
  // Minimum width: the CoM creeps inward to s_y and arrives slowly.
  const AxisPair creep = State(Tv4State().x.x, Tv4State().x.v, 0.051, -0.06);
  const StepOutputs prev = NominalOutputs(p, kWalk, Side::kRight, 0.3);
  const StepOutputs narrow = ComputeCaptureStep(p, Input(creep, Side::kRight, 0.3, 0.5, kWalk), prev);
  REQUIRE(narrow.timing == TimingCase::kNormal);
  REQUIRE(FootPlacement(g, Side::kRight, n.tau_s, narrow.end_state).y() < p.limits.step_width_m.lo);
  CHECK(narrow.step_A.y() == Approx(p.limits.step_width_m.lo).margin(1e-15));
  // A large forward push: |L_x| ≤ L_x,max and the ZMP at the toe limit.
  const StepOutputs lng = Tv4Cycle(1.5, 0.0);
  CHECK(lng.step_A.x() == Approx(p.limits.step_length_max_m).margin(1e-15));
  CHECK(lng.zmp_A.x() == Approx(p.limits.zmp_x_m.hi).margin(1e-15));
  // Turning on the opening step, with a command beyond the maximum: ψ = γ.
  const StepOutputs prev_turn = NominalOutputs(p, Cmd(0, 0, 1.0), Side::kRight, 0.8);
  const AxisPair c0 = NominalStartState(g, Cmd(0, 0), Side::kRight);
  const StepOutputs turn =
      ComputeCaptureStep(p, Input(c0, Side::kRight, 0.8, 0.0, Cmd(0, 0, 1.0)), prev_turn);
  CHECK(turn.step_yaw_rad == Approx(g.gamma).margin(1e-15));
  CHECK(turn.step_A.y() == Approx(2.0 * g.beta).margin(1e-9));
  CHECK(turn.step_A.x() == Approx(0.0).margin(1e-12));
}

TEST_CASE("A non-finite state holds the previous outputs and flags the risk", "[capture_step]") {
  const ControlParams p = DefaultParams();
  AxisPair c = Tv4State();
  c.y.v = std::numeric_limits<double>::quiet_NaN();
  const StepOutputs prev = Tv4Cycle(0.0, 0.0);
  const StepOutputs o = ComputeCaptureStep(p, Input(c, Side::kRight, 0.5, 0.3, kWalk), prev);
  CHECK(o.timing == TimingCase::kNonFinite);
  CHECK(o.lateral_fall_risk);
  CHECK(std::isfinite(o.time_to_step_s));
  CHECK(o.step_A == prev.step_A);
  CHECK(o.zmp_A == prev.zmp_A);
}
