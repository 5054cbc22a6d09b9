// Closed-loop behaviour of both controllers against the exact LIPM (ideal_lipm_loop.h),
// docs/controller.md §11 "Closed-loop behaviour". The numbers asserted here were measured
// with this loop (8 ms period unless stated); each assertion can fail if the behaviour breaks.
#include <catch2/catch.hpp>

#include <cmath>

#include "control/control_test_util.h"
#include "control/ideal_lipm_loop.h"

using namespace gaitproof;
using namespace gaitproof::control;
using namespace gaitproof::control::testing;

namespace {

const VelocityCommand kWalk = Cmd(0.0625, 0.0);

LoopConfig Walk(const char* kind = "capture_step", double duration_s = 11.9) {
  LoopConfig c;
  c.options.kind = kind;
  c.v = kWalk;
  c.duration_s = duration_s;
  return c;
}

LoopConfig Pushed(const char* kind, Vec2 dv_A, std::int64_t step = 4) {
  LoopConfig c = Walk(kind, 14.0);
  c.kick = VelocityKick{step, 0.3, dv_A};
  return c;
}

void CheckNominalStep(const StepRecord& s, double tol) {
  INFO("step starting at t = " << s.t_start_s << " (" << SideName(s.support) << " support)");
  CHECK(s.duration_s == Approx(0.8).margin(tol));
  CHECK(s.step_A.x() == Approx(0.05).margin(tol));
  CHECK(s.step_A.y() == Approx(Lambda(s.support) * 0.1).margin(tol));
}

}  // namespace

TEST_CASE("Undisturbed walking at v = (0.0625, 0) is periodic", "[closed_loop]") {
  for (double period_s : {0.008, 0.001}) {
    INFO("period " << period_s << " s");
    LoopConfig c = Walk();
    c.options.period_s = period_s;
    const LoopResult r = RunIdealLipm(c);
    REQUIRE_FALSE(r.fell);
    CHECK(r.all_commands_finite);
    CHECK_FALSE(r.any_fall_risk);
    REQUIRE(r.steps.size() == 14);  // 11.9 s / 0.8 s
    for (const StepRecord& s : r.steps) {
      CheckNominalStep(s, 1e-6);
      CHECK(s.max_abs_zmp_x_m < 1e-6);
      CHECK(s.max_abs_zmp_y_m < 1e-6);
      CHECK(std::abs(s.com_start_A.y()) == Approx(0.05).margin(1e-6));
      CHECK(s.com_start_A.x() == Approx(-0.025).margin(1e-6));
    }
    // Alternating support, and the mean forward speed equals the command (§4 calibration).
    CHECK(r.steps[1].support == Side::kLeft);
    CHECK(r.support_W.p_W.x() / (0.8 * 14.0) == Approx(0.0625).margin(1e-6));
    CHECK(r.support_W.p_W.y() == Approx(0.0).margin(1e-5));
  }
}

TEST_CASE("T-breve is reset to 2 tau at the exchange time, also inside a period", "[closed_loop]") {
  const LoopResult r = RunIdealLipm(Pushed("capture_step", Vec2(0.0, 0.15)));
  REQUIRE(r.first_commands_after_exchange.size() + 1 >= r.steps.size());
  bool saw_mid_period_exchange = false;
  for (const StepCommand& c : r.first_commands_after_exchange) {
    CHECK(c.t_step_s >= -1e-12);
    CHECK(c.t_step_s <= 0.008 + 1e-12);  // at most one period late
    CHECK(c.t_step_s + c.nominal_remaining_s == Approx(0.8).margin(1e-12));
    saw_mid_period_exchange = saw_mid_period_exchange || c.t_step_s > 1e-6;
  }
  CHECK(saw_mid_period_exchange);  // the shortened step ends between two ticks
}

TEST_CASE("A moderate outward lateral push is recovered, later steps return to nominal",
          "[closed_loop]") {
  // +0.15 m/s at t = 0.3 s of the 5th step (right support, +y outward): the TV-5 case.
  const LoopResult r = RunIdealLipm(Pushed("capture_step", Vec2(0.0, 0.15)));
  REQUIRE_FALSE(r.fell);
  CHECK(r.all_commands_finite);
  CHECK_FALSE(r.any_fall_risk);
  REQUIRE(r.steps.size() >= 12);
  for (int i = 0; i < 4; ++i) CheckNominalStep(r.steps[i], 1e-6);
  // The pushed step: the lateral ZMP saturates at the outer edge and the step is shortened
  // (measured 0.5759 s; TV-5 predicts 0.3 + 0.273 for a push exactly at 0.3 s).
  const StepRecord& pushed = r.steps[4];
  CHECK(pushed.max_abs_zmp_y_m == Approx(0.015).margin(1e-12));
  CHECK(pushed.duration_s == Approx(0.5759).margin(1e-3));
  CHECK(pushed.step_A.y() == Approx(0.0904).margin(1e-3));
  // The next step is nearly nominal, from the second step on it is nominal.
  CHECK(r.steps[5].duration_s == Approx(0.8).margin(1e-6));
  CHECK(r.steps[5].step_A.y() == Approx(-0.1).margin(1e-4));
  for (std::size_t i = 7; i < r.steps.size(); ++i) CheckNominalStep(r.steps[i], 1e-6);
}

TEST_CASE("A small lateral push changes the width only, not the step time", "[closed_loop]") {
  const LoopResult r = RunIdealLipm(Pushed("capture_step", Vec2(0.0, 0.05)));
  REQUIRE_FALSE(r.fell);
  const StepRecord& pushed = r.steps[4];
  CHECK(pushed.duration_s == Approx(0.8).margin(1e-6));  // Z_y stays inside its clamp
  CHECK(pushed.max_abs_zmp_y_m < 0.015);
  CHECK(pushed.max_abs_zmp_y_m > 0.008);
  CHECK(pushed.step_A.y() < 0.095);                      // TV-5: 0.092058 at exactly 0.3 s
  for (std::size_t i = 6; i < r.steps.size(); ++i) CheckNominalStep(r.steps[i], 1e-5);
}

TEST_CASE("A moderate sagittal push changes x_offset and L_x on that step only",
          "[closed_loop]") {
  const LoopResult r = RunIdealLipm(Pushed("capture_step", Vec2(0.05, 0.0)));
  REQUIRE_FALSE(r.fell);
  CHECK_FALSE(r.any_fall_risk);
  for (int i = 0; i < 4; ++i) CheckNominalStep(r.steps[i], 1e-6);
  const StepRecord& pushed = r.steps[4];
  CHECK(pushed.max_abs_zmp_x_m == Approx(0.0085).margin(2e-4));  // TV-6: 0.008460
  CHECK(pushed.step_A.x() - 0.05 > 4e-5);                         // TV-6: +5.4e-5
  CHECK(pushed.duration_s == Approx(0.8).margin(1e-6));
  CHECK(pushed.max_abs_zmp_y_m < 1e-6);
  // Afterwards: the ZMP stays within 2 % of the pushed step's offset and the steps are nominal.
  for (std::size_t i = 5; i < r.steps.size(); ++i) {
    CHECK(r.steps[i].max_abs_zmp_x_m < 0.02 * pushed.max_abs_zmp_x_m);
    CheckNominalStep(r.steps[i], 5e-6);
  }
}

TEST_CASE("A large inward push raises the crossing flag and falls without NaN", "[closed_loop]") {
  // −0.2 m/s (toward the stance foot) at t = 0.3 s of a right-support step.
  const LoopResult r = RunIdealLipm(Pushed("capture_step", Vec2(0.0, -0.2)));
  CHECK(r.any_fall_risk);
  CHECK(r.all_commands_finite);
  CHECK(r.fell);                     // the LIPM leaves the 0.3 m radius ...
  CHECK(r.steps.size() == 4);        // ... during the pushed step
  CHECK(r.t_end_s < 4 * 0.8 + 1.2);  // before T_max of that step has elapsed
}

TEST_CASE("A moderate inward push is survived through the crossing case", "[closed_loop]") {
  // −0.1 m/s: the flag is raised for a while (step extended to about 0.889 s), then it recovers.
  const LoopResult r = RunIdealLipm(Pushed("capture_step", Vec2(0.0, -0.1)));
  REQUIRE_FALSE(r.fell);
  CHECK(r.steps[4].fall_risk);
  CHECK(r.steps[4].duration_s == Approx(0.8886).margin(1e-3));
  CHECK(r.steps[4].step_A.y() > 0.11);
  for (std::size_t i = 7; i < r.steps.size(); ++i) CheckNominalStep(r.steps[i], 1e-6);
}

TEST_CASE("Diagonal walking alternates widths 2 zeta and 2 beta", "[closed_loop]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  LoopConfig c = Walk();
  c.v = Cmd(0.0625, 0.5 * g.vy_max);
  const LoopResult r = RunIdealLipm(c);
  REQUIRE_FALSE(r.fell);
  REQUIRE(r.steps.size() >= 10);
  const double zeta = 0.0625;
  for (const StepRecord& s : r.steps) {
    INFO("step at t = " << s.t_start_s);
    // Right support (λ = sgn(v_y)) is the leading step to the left.
    const double width = s.support == Side::kRight ? 2.0 * zeta : 2.0 * g.beta;
    CHECK(Lambda(s.support) * s.step_A.y() == Approx(width).margin(1e-4));
    CHECK(s.duration_s == Approx(0.872919).margin(1e-5));  // T̆ = 2τ(ζ) for both legs
    CHECK(s.step_A.x() == Approx(2.0 * 0.031411).margin(1e-5));
  }
  // Net lateral speed between two right-support phases 8 steps apart: 2(ζ − β) per two
  // steps; measured 0.0143 m/s for 0.0144 commanded (§4: the map is only nearly linear).
  REQUIRE(r.support_history.size() >= 9);
  const std::size_t a = 0, b = 8;
  REQUIRE(r.steps[a].support == r.steps[b].support);
  const double dy = r.support_history[b].p_W.y() - r.support_history[a].p_W.y();
  const double dt = r.steps[b].t_start_s - r.steps[a].t_start_s;
  CHECK(dy == Approx(4.0 * 2.0 * (zeta - g.beta)).margin(1e-3));
  CHECK(dy / dt == Approx(0.5 * g.vy_max).margin(3e-4));
}

TEST_CASE("Turning in place yaws on opening steps only and accumulates the heading",
          "[closed_loop]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  LoopConfig c = Walk();
  c.v = Cmd(0.0, 0.0, 0.5 * g.vyaw_max);  // left turn: opening steps have right support
  const LoopResult r = RunIdealLipm(c);
  REQUIRE_FALSE(r.fell);
  REQUIRE(r.steps.size() == 14);
  int opening = 0;
  for (const StepRecord& s : r.steps) {
    if (s.support == Side::kRight) {
      CHECK(s.yaw_rad == Approx(0.5 * g.gamma).margin(1e-12));
      ++opening;
    } else {
      CHECK(s.yaw_rad == 0.0);
    }
    CHECK(Lambda(s.support) * s.step_A.y() == Approx(0.1).margin(1e-4));
    CHECK(std::abs(s.step_A.x()) < 1e-4);
    CHECK(s.duration_s == Approx(0.8).margin(1e-6));
  }
  CHECK(r.support_W.yaw_rad == Approx(opening * 0.5 * g.gamma).margin(1e-12));
  CHECK(opening == 7);
  // In place: the feet stay near the start (the support foot alternates by 0.1 m).
  CHECK(r.support_W.p_W.norm() < 0.15);
}

TEST_CASE("The open-loop baseline walks undisturbed on the nominal gait", "[closed_loop][open_loop]") {
  const LoopResult r = RunIdealLipm(Walk("open_loop"));
  REQUIRE_FALSE(r.fell);
  CHECK(r.all_commands_finite);
  REQUIRE(r.steps.size() == 14);
  for (const StepRecord& s : r.steps) {
    CheckNominalStep(s, 1e-9);
    CHECK(s.max_abs_zmp_x_m < 1e-6);
    CHECK(s.max_abs_zmp_y_m < 1e-6);
    CHECK(std::abs(s.com_start_A.y()) == Approx(0.05).margin(1e-6));
  }
  // Without capture-point tracking the nominal orbit itself is unstable: rounding alone grows
  // by e^{C·0.8} = 141 per step, so it must not be expected to walk for long.
  LoopConfig no_tracking = Walk("open_loop", 12.0);
  no_tracking.options.open_loop_cp_tracking = false;
  const LoopResult nt = RunIdealLipm(no_tracking);
  CHECK(nt.all_commands_finite);
  for (const StepRecord& s : nt.steps) CHECK(s.max_abs_zmp_y_m == 0.0);
}

TEST_CASE("Same push: the closed loop recovers, the open-loop baseline falls",
          "[closed_loop][open_loop]") {
  // Measured push thresholds at t = 0.3 s of step 5 (0.005 m/s resolution, 14 s runs):
  // capture_step survives outward 0.61, inward 0.12, forward 0.205, backward 0.23 m/s;
  // open_loop (k = 1) survives 0.09 / 0.09 / 0.185 / 0.185 m/s.
  for (const Vec2& dv : {Vec2(0.0, 0.15), Vec2(0.0, 0.30), Vec2(0.0, -0.10)}) {
    INFO("push dv_A = (" << dv.x() << ", " << dv.y() << ") m/s");
    const LoopResult closed = RunIdealLipm(Pushed("capture_step", dv));
    const LoopResult open = RunIdealLipm(Pushed("open_loop", dv));
    CHECK_FALSE(closed.fell);
    CHECK(open.fell);
    CHECK(open.all_commands_finite);
    CHECK(open.steps.size() <= 6);
  }
  // A small push is within reach of the ankle strategy alone: both recover.
  const LoopResult small_open = RunIdealLipm(Pushed("open_loop", Vec2(0.0, 0.05)));
  CHECK_FALSE(small_open.fell);
  for (std::size_t i = 7; i < small_open.steps.size(); ++i) CheckNominalStep(small_open.steps[i], 1e-6);
  // A sagittal push near the baseline's limit: the closed loop survives one it does not.
  CHECK_FALSE(RunIdealLipm(Pushed("capture_step", Vec2(0.2, 0.0))).fell);
  CHECK(RunIdealLipm(Pushed("open_loop", Vec2(0.2, 0.0))).fell);
  // Without CP tracking even a 0.02 m/s push makes the baseline fall.
  LoopConfig weak = Pushed("open_loop", Vec2(0.0, 0.02));
  weak.options.open_loop_cp_tracking = false;
  CHECK(RunIdealLipm(weak).fell);
  CHECK_FALSE(RunIdealLipm(Pushed("capture_step", Vec2(0.0, 0.02))).fell);
}
