// zmp_in_support_polygon (docs/monitors.md §1.2, §1.3): margin = sd(ZMP, polygon) − δ_safe, with
// undefined samples counted and never passed.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "core/robot_spec.h"
#include "monitors/zmp_in_support_polygon.h"
#include "truth_builders.h"

using namespace gaitproof;
using test::NominalTruth;

namespace {
Requirement ZmpRequirement(double safety_m) {
  Requirement r;
  r.id = "ZMP-01";
  r.monitor = "zmp_in_support_polygon";
  r.safety_margin_m = safety_m;
  return r;
}
}  // namespace

TEST_CASE("ZMP at the ankle has margin r_in - safety margin, verdict fields are filled") {
  ZmpInSupportPolygonMonitor m(ZmpRequirement(0.005), RobotSpec{});
  const double dt = 0.008;
  for (int k = 0; k < 10; ++k) m.Observe(NominalTruth(k * dt), StepCommand{}, dt);
  const Verdict v = m.GetVerdict();
  CHECK(v.passed);
  CHECK(v.requirement_id == "ZMP-01");
  CHECK(v.monitor == "zmp_in_support_polygon");
  CHECK(v.unit == "m");
  CHECK(v.char_scale == Approx(0.040));
  CHECK(v.worst_margin == Approx(0.035).margin(1e-12));
  CHECK(v.n_samples == 10);
  CHECK(v.reason.find("safety_margin_m=0.005") != std::string::npos);
}

TEST_CASE("ZMP margins follow the docs/monitors.md §1.2 table on the true (rotated) foot") {
  ZmpInSupportPolygonMonitor m(ZmpRequirement(0.0), RobotSpec{});
  Truth tr = NominalTruth(0.0);
  tr.feet[0].pose = Pose2{Vec2(0.10, -0.05), 0.3};
  tr.zmp_W = Vec2(0.15, -0.02);
  CHECK(m.Margin(tr) == Approx(0.003367569).margin(1e-9));
  tr.zmp_W = Vec2(0.10, 0.0);
  CHECK(m.Margin(tr) == Approx(-0.007766824).margin(1e-9));
}

TEST_CASE("ZMP outside the sole fails with first violation time and duration") {
  ZmpInSupportPolygonMonitor m(ZmpRequirement(0.005), RobotSpec{});
  const double dt = 0.01;
  for (int k = 0; k < 10; ++k) {
    Truth tr = NominalTruth(k * dt);
    if (k >= 4 && k < 7) tr.zmp_W = Vec2(0.07, 0.0);  // 0.01 m beyond the toe
    m.Observe(tr, StepCommand{}, dt);
  }
  const Verdict v = m.GetVerdict();
  CHECK_FALSE(v.passed);
  CHECK(v.worst_margin == Approx(-0.015).margin(1e-12));
  REQUIRE(v.first_violation_s.has_value());
  CHECK(*v.first_violation_s == Approx(0.04));
  CHECK(v.t_worst_s == Approx(0.04));
  CHECK(v.violation_duration_s == Approx(0.03));
}

TEST_CASE("Double support uses the hull of both true soles in contact") {
  ZmpInSupportPolygonMonitor m(ZmpRequirement(0.0), RobotSpec{});
  Truth tr = NominalTruth(0.0);
  tr.feet[0].pose = Pose2{Vec2(0.0, -0.05), 0.0};
  tr.feet[1].pose = Pose2{Vec2(0.05, 0.05), 0.0};
  tr.feet[1].in_contact = true;
  tr.zmp_W = Vec2(0.02, 0.0);
  CHECK(m.Margin(tr) == Approx(0.076026311).margin(1e-9));
  tr.feet[1].in_contact = false;  // single support on the right sole: (0.02, 0) is outside it
  CHECK(m.Margin(tr) < 0.0);
}

TEST_CASE("Undefined ZMP samples (invalid, no contact, NaN, flight) are counted, never a pass or a 0") {
  ZmpInSupportPolygonMonitor m(ZmpRequirement(0.005), RobotSpec{});
  const double dt = 0.01;
  Truth invalid = NominalTruth(0.0);
  invalid.zmp_valid = false;
  m.Observe(invalid, StepCommand{}, dt);
  Truth flying = NominalTruth(0.01);
  flying.feet[0].in_contact = false;
  m.Observe(flying, StepCommand{}, dt);
  Truth nan = NominalTruth(0.02);
  nan.zmp_W.x() = std::nan("");
  m.Observe(nan, StepCommand{}, dt);
  Truth lifted = NominalTruth(0.025);
  lifted.g_eff_mps2 = -0.5;  // a vertical push beyond m·g: flight, not a ZMP margin
  m.Observe(lifted, StepCommand{}, dt);
  Verdict v = m.GetVerdict();
  CHECK(v.n_samples == 0);
  CHECK(v.undefined_duration_s == Approx(0.04));
  CHECK_FALSE(v.passed);
  CHECK(v.worst_margin == std::numeric_limits<double>::infinity());
  m.Observe(NominalTruth(0.03), StepCommand{}, dt);
  v = m.GetVerdict();
  CHECK(v.passed);
  CHECK(v.worst_margin == Approx(0.035));
  CHECK(v.undefined_duration_s == Approx(0.04));
}

TEST_CASE("Saturated-ZMP samples are counted in the reason text") {
  ZmpInSupportPolygonMonitor m(ZmpRequirement(0.005), RobotSpec{});
  Truth tr = NominalTruth(0.0);
  tr.zmp_saturated = true;
  m.Observe(tr, StepCommand{}, 0.01);
  m.Observe(tr, StepCommand{}, 0.01);
  CHECK(m.GetVerdict().reason.find("zmp_saturated_samples=2") != std::string::npos);
}

TEST_CASE("A ZMP monitor with a safety margin gives the default monitor's margin, zmp_margin, bit for bit") {
  // The formula signal zmp_margin is read from ZMP-01 (safety margin 0.005) instead of being
  // computed by a second monitor with no safety margin (monitors/registry.cc MakeMonitors).
  ZmpInSupportPolygonMonitor shifted(ZmpRequirement(0.005), RobotSpec{});
  ZmpInSupportPolygonMonitor plain(ZmpRequirement(0.0), RobotSpec{});
  CHECK(std::isnan(shifted.LastUnshiftedMargin()));
  const double dt = 0.008;
  int inside = 0, outside = 0, undefined = 0;
  for (int k = 0; k < 2000; ++k) {
    Truth tr = NominalTruth(k * dt);
    // ZMP on a grid around and beyond the sole, double support every third sample, the pose rotated.
    tr.feet[0].pose = Pose2{Vec2(0.01 * std::sin(0.3 * k), -0.02), 0.001 * k};
    tr.feet[1].in_contact = k % 3 == 0;
    tr.zmp_W = Vec2(-0.15 + 0.0003 * (k % 1000), 0.12 * std::cos(0.17 * k));
    if (k % 97 == 0) tr.zmp_valid = false;
    if (k % 89 == 0) tr.zmp_W = Vec2(0.0, 0.0);  // an exact vertex-free inside point
    shifted.Observe(tr, StepCommand{}, dt);
    plain.Observe(tr, StepCommand{}, dt);
    const double d = shifted.LastUnshiftedMargin();
    INFO("k = " << k);
    if (std::isnan(plain.LastMargin())) {
      CHECK(std::isnan(d));
      CHECK(std::isnan(shifted.LastMargin()));
      ++undefined;
      continue;
    }
    (d > 0.0 ? inside : outside) += 1;
    CHECK(std::signbit(d) == std::signbit(plain.LastMargin()));
    CHECK(d == plain.LastMargin());
    CHECK(plain.LastUnshiftedMargin() == plain.LastMargin());
    CHECK(shifted.LastMargin() == d - 0.005);
    CHECK(shifted.LastMargin() == shifted.Margin(tr));
    CHECK(d == shifted.Distance(tr));
  }
  CHECK(inside > 100);
  CHECK(outside > 100);
  CHECK(undefined > 10);
}
