// capture_point_bounded: the docs/monitors.md §2.3 nominal-gait margin trace (all columns) and the
// monitor's verdict on one nominal step.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/robot_spec.h"
#include "monitors/capture_point_bounded.h"
#include "monitors/capture_region.h"
#include "truth_builders.h"

using namespace gaitproof;
using test::NominalTruth;

namespace {
Requirement CaptureRequirement() {
  Requirement r;
  r.id = "CP-01";
  r.monitor = "capture_point_bounded";
  return r;
}
}  // namespace

TEST_CASE("Nominal ICP grows as xi(0) e^{w0 t} (trace |xi| column)") {
  const double rows[][2] = {{0.0, 0.000787}, {0.2, 0.002714}, {0.4, 0.009360}, {0.5, 0.017382},
                            {0.6, 0.032281}, {0.7, 0.059951}, {0.8, 0.111337}};
  for (const auto& w : rows) {
    INFO("t = " << w[0]);
    CHECK(NominalTruth(w[0]).CapturePointW().norm() == Approx(w[1]).margin(1e-6));
  }
  // The §2.2 end values: 0.0993 m lateral and 0.0504 m sagittal at the next exchange.
  CHECK(NominalTruth(0.8).CapturePointW().y() == Approx(0.0993).margin(1e-4));
  CHECK(NominalTruth(0.8).CapturePointW().x() == Approx(0.0504).margin(1e-4));
}

TEST_CASE("Nominal-gait margin trace (docs/monitors.md §2.3 table, every column)") {
  const RobotSpec spec;
  const CapturePointBoundedMonitor monitor(CaptureRequirement(), spec);
  const BoxCaptureLimits& lim = monitor.limits();
  const double w0 = test::Omega0();
  // t, iso earliest, iso planned, box earliest, box planned, 0-step box
  const double rows[][6] = {{0.0, 0.024301, 0.015061, 0.015702, 0.015429, 0.014298},
                            {0.2, 0.047079, 0.015211, 0.017420, 0.016480, 0.012580},
                            {0.4, 0.125640, 0.015728, 0.023348, 0.020103, 0.006652},
                            {0.5, 0.117618, 0.016353, 0.030503, 0.024477, -0.000503},
                            {0.6, 0.102719, 0.017512, 0.043791, 0.032600, -0.013791},
                            {0.7, 0.075049, 0.019665, 0.068469, 0.047686, -0.038469},
                            {0.8, 0.023663, 0.023663, 0.075702, 0.075702, -0.084298}};
  for (const auto& w : rows) {
    const double t = w[0];
    INFO("t = " << t);
    const Truth tr = NominalTruth(t);
    const Vec2 xi = tr.CapturePointW();  // stance ankle at the origin, yaw 0: {A} = {W}
    const double r = lim.CopInscribedRadius(), l = lim.step_x_m.hi, dts = lim.min_step_time_s;
    const double earliest = FirstStepDelay(dts, t), planned = 0.8 - t;
    CHECK(IsotropicCaptureRadius(1, r, l, earliest, dts, w0) - xi.norm() == Approx(w[1]).margin(1e-6));
    CHECK(IsotropicCaptureRadius(1, r, l, planned, dts, w0) - xi.norm() == Approx(w[2]).margin(1e-6));
    CHECK(monitor.Margin(tr) == Approx(w[3]).margin(1e-6));  // the requirement: box N = ∞, earliest
    CHECK(BoxSignedDistance(BoxCaptureRegion(lim, Side::kRight, 8, planned, w0), xi) ==
          Approx(w[4]).margin(1e-6));
    const CaptureBox clamps = BoxCaptureRegion(lim, Side::kRight, 0, earliest, w0);
    if (t < 0.75) {
      CHECK(BoxSignedDistance(clamps, xi) == Approx(w[5]).margin(1e-6));
    } else {
      // At t = 0.8 ξ = (0.0504, 0.0993) is outside the clamp box in both axes. The table's
      // −0.084298 is the per-axis value −max(ξ_x − 0.03, ξ_y − 0.015), i.e. the outside shortcut
      // that §1.2 and §2.3 reject; the Euclidean distance the spec prescribes is −0.0867206.
      const double per_axis = -std::max(xi.x() - clamps.x_m.hi, xi.y() - clamps.y_m.hi);
      CHECK(per_axis == Approx(w[5]).margin(1e-6));
      CHECK(BoxSignedDistance(clamps, xi) == Approx(-0.0867206).margin(1e-6));
    }
  }
}

TEST_CASE("0-step margin against the full sole turns negative at t = 0.653 s (docs/monitors.md §2.4)") {
  const CapturePointBoundedMonitor monitor(CaptureRequirement(), RobotSpec{});
  CHECK(monitor.ZeroStepMargin(NominalTruth(0.0)) > 0.0);
  CHECK(monitor.ZeroStepMargin(NominalTruth(0.652)) > 0.0);
  CHECK(monitor.ZeroStepMargin(NominalTruth(0.654)) < 0.0);
}

TEST_CASE("capture_point_bounded passes one nominal step, its worst margin is at the exchange") {
  const RobotSpec spec;
  CapturePointBoundedMonitor monitor(CaptureRequirement(), spec);
  const double dt = 0.008;
  for (int k = 0; k <= 100; ++k) monitor.Observe(NominalTruth(k * dt), StepCommand{}, dt);
  const Verdict v = monitor.GetVerdict();
  CHECK(v.passed);
  CHECK(v.requirement_id == "CP-01");
  CHECK(v.monitor == "capture_point_bounded");
  CHECK(v.unit == "m");
  CHECK(v.n_samples == 101);
  CHECK(v.worst_margin == Approx(0.015702).margin(1e-6));
  CHECK(v.t_worst_s == 0.0);
  CHECK_FALSE(v.first_violation_s.has_value());
  CHECK(v.char_scale == Approx(0.026014).margin(1e-6));  // isotropic d_∞ at r = 0.015 (§4)
  CHECK(v.reason.find("T_min_s=0.4") != std::string::npos);
  CHECK(v.reason.find("N=8") != std::string::npos);
}

TEST_CASE("The plain fixed-delay radius would reject nominal walking, the monitor does not") {
  const Truth late = NominalTruth(0.79);
  const double w0 = test::Omega0();
  CHECK(IsotropicCaptureRadius(kInfiniteSteps, 0.015, 0.12, 0.4, 0.4, w0) - late.CapturePointW().norm() < 0.0);
  const CapturePointBoundedMonitor monitor(CaptureRequirement(), RobotSpec{});
  CHECK(monitor.Margin(late) > 0.0);
}

TEST_CASE("capture_point_bounded: pushed ICP fails, left stance mirrors, frames follow the stance foot") {
  const CapturePointBoundedMonitor monitor(CaptureRequirement(), RobotSpec{});
  // Outer-edge push at the exchange: ξ_y below −0.015 cannot be saved by stepping.
  Truth tr = NominalTruth(0.0);
  tr.com_vel_W.y() -= 0.2;
  const double xi_y = tr.CapturePointW().y();
  REQUIRE(xi_y < -0.015);
  CHECK(monitor.Margin(tr) == Approx(-(-0.015 - xi_y)).margin(1e-12));

  // The same state mirrored to a left stance gives the same margin.
  Truth mirrored = NominalTruth(0.3);
  const double m_right = monitor.Margin(mirrored);
  mirrored.support = Side::kLeft;
  std::swap(mirrored.feet[0], mirrored.feet[1]);
  mirrored.feet[1].pose = Pose2{Vec2(0.0, 0.0), 0.0};
  mirrored.com_W.y() = -mirrored.com_W.y();
  mirrored.com_vel_W.y() = -mirrored.com_vel_W.y();
  CHECK(monitor.Margin(mirrored) == Approx(m_right).margin(1e-12));

  // A translated and yawed stance foot: the margin is computed in {A}.
  Truth moved = NominalTruth(0.3);
  const Pose2 stance{Vec2(1.0, -2.0), 0.7};
  moved.feet[0].pose = stance;
  const Vec2 c = stance.ToWorld(Vec2(moved.com_W.x(), moved.com_W.y()));
  const Vec2 cv = stance.DirToWorld(Vec2(moved.com_vel_W.x(), moved.com_vel_W.y()));
  moved.com_W.x() = c.x();
  moved.com_W.y() = c.y();
  moved.com_vel_W.x() = cv.x();
  moved.com_vel_W.y() = cv.y();
  CHECK(monitor.Margin(moved) == Approx(m_right).margin(1e-12));
}

TEST_CASE("capture_point_bounded: undefined samples are counted, never passed") {
  CapturePointBoundedMonitor monitor(CaptureRequirement(), RobotSpec{});
  Truth tr = NominalTruth(0.1);
  tr.omega0_radps = 0.0;
  monitor.Observe(tr, StepCommand{}, 0.008);
  tr = NominalTruth(0.1);
  tr.com_vel_W.x() = std::nan("");
  monitor.Observe(tr, StepCommand{}, 0.008);
  Verdict v = monitor.GetVerdict();
  CHECK(v.n_samples == 0);
  CHECK(v.undefined_duration_s == Approx(0.016));
  CHECK_FALSE(v.passed);
  monitor.Observe(NominalTruth(0.2), StepCommand{}, 0.008);
  v = monitor.GetVerdict();
  CHECK(v.passed);
  CHECK(v.n_samples == 1);
}

TEST_CASE("capture_point_bounded subtracts the safety margin") {
  Requirement r = CaptureRequirement();
  r.safety_margin_m = 0.002;
  const CapturePointBoundedMonitor monitor(r, RobotSpec{});
  CHECK(monitor.Margin(NominalTruth(0.0)) == Approx(0.015702 - 0.002).margin(1e-6));
}

TEST_CASE("capture_point_bounded with a safety margin gives the default monitor's margin, cp_margin, bit for bit") {
  Requirement r = CaptureRequirement();
  r.safety_margin_m = 0.002;
  CapturePointBoundedMonitor shifted(r, RobotSpec{});
  CapturePointBoundedMonitor plain(CaptureRequirement(), RobotSpec{});
  int defined = 0;
  for (int k = 0; k <= 200; ++k) {
    Truth tr = NominalTruth(k * 0.004);
    if (k % 37 == 0) tr.omega0_radps = 0.0;
    shifted.Observe(tr, StepCommand{}, 0.004);
    plain.Observe(tr, StepCommand{}, 0.004);
    INFO("k = " << k);
    if (std::isnan(plain.LastMargin())) {
      CHECK(std::isnan(shifted.LastUnshiftedMargin()));
      continue;
    }
    ++defined;
    CHECK(shifted.LastUnshiftedMargin() == plain.LastMargin());
    CHECK(plain.LastUnshiftedMargin() == plain.LastMargin());
    CHECK(shifted.LastMargin() == shifted.LastUnshiftedMargin() - 0.002);
    CHECK(shifted.LastMargin() == shifted.Margin(tr));
  }
  CHECK(defined > 190);
}

TEST_CASE("The monitor's isotropic diagnostic is the trace's iso d_1 column when N = 1") {
  Requirement r = CaptureRequirement();
  r.params.Get<CaptureRegionParameters>().capture_steps = 1;
  const CapturePointBoundedMonitor monitor(r, RobotSpec{});
  const double rows[][2] = {{0.0, 0.024301}, {0.2, 0.047079}, {0.4, 0.125640}, {0.6, 0.102719},
                            {0.8, 0.023663}};
  for (const auto& w : rows) {
    INFO("t = " << w[0]);
    CHECK(monitor.IsotropicMargin(NominalTruth(w[0])) == Approx(w[1]).margin(1e-6));
  }
  CapturePointBoundedMonitor running(r, RobotSpec{});
  for (int k = 0; k <= 100; ++k) running.Observe(NominalTruth(k * 0.008), StepCommand{}, 0.008);
  // The worst isotropic margin of the step is just before the next exchange (0.023663 at
  // t = 0.8), reported as a diagnostic.
  const std::string reason = running.GetVerdict().reason;
  CHECK(reason.find("iso_worst_m=0.02366") != std::string::npos);
  CHECK(reason.find("iso_t_worst_s=0.8") != std::string::npos);
}
