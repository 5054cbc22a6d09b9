// fall (docs/monitors.md §3): each reason on synthetic Truth sequences, latching, t_fall,
// debounce, the margin convention and fall_predicted.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "core/robot_spec.h"
#include "monitors/fall.h"
#include "truth_builders.h"

using namespace gaitproof;
using test::NominalTruth;

namespace {
Requirement FallRequirement() {
  Requirement r;
  r.id = "FALL-01";
  r.monitor = "fall";
  return r;
}

/// Standing still over the ankle with a fixed time base; `edit` changes sample k.
void Run(FallMonitor& m, int samples, double dt, const std::function<void(int, Truth&)>& edit) {
  for (int k = 0; k < samples; ++k) {
    Truth tr = NominalTruth(0.0);
    tr.com_W = Vec3(0.0, 0.0, test::kZ0);
    tr.com_vel_W = Vec3(0.0, 0.0, 0.0);
    tr.tilt_rad = 0.0;
    tr.t_s = k * dt;
    tr.t_since_exchange_s = 0.0;
    edit(k, tr);
    m.Observe(tr, StepCommand{}, dt);
  }
}
}  // namespace

TEST_CASE("Nominal step: no fall, no prediction, margin 1 - lean/theta_fall") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  const double dt = 0.008;
  for (int k = 0; k <= 100; ++k) m.Observe(NominalTruth(k * dt), StepCommand{}, dt);
  CHECK_FALSE(m.fallen());
  CHECK_FALSE(m.Terminal());
  CHECK_FALSE(m.fall_predicted_s().has_value());
  const Verdict v = m.GetVerdict();
  CHECK(v.passed);
  CHECK(v.unit == "1");
  CHECK(v.monitor == "fall");
  CHECK(v.requirement_id == "FALL-01");
  // Largest lean of the step is at the exchange, |c| = |(−0.025, 0.05)|.
  const double lean = std::atan(std::hypot(0.025, 0.05) / test::kZ0);
  CHECK(v.worst_margin == Approx(1.0 - lean / 0.785398).margin(1e-9));
  CHECK(v.reason.find("fall_predicted_s=none") != std::string::npos);
}

TEST_CASE("Tilt above 45 deg latches a fall at that sample, later samples are ignored") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  Run(m, 20, 0.01, [](int k, Truth& tr) {
    tr.tilt_rad = 0.1 * k;  // crosses 0.785398 between k = 7 and k = 8
    if (k >= 12) tr.tilt_rad = 0.0;  // "getting up" must not unlatch
  });
  CHECK(m.fallen());
  CHECK(m.Terminal());
  CHECK(m.reason() == FallMonitor::Reason::kTilt);
  REQUIRE(m.t_fall_s().has_value());
  CHECK(*m.t_fall_s() == Approx(0.08));
  CHECK(m.margins_at_fall()[0] == Approx(1.0 - 0.8 / 0.785398).margin(1e-9));
  const Verdict v = m.GetVerdict();
  CHECK_FALSE(v.passed);
  CHECK(v.n_samples == 9);  // frozen at t_fall
  REQUIRE(v.first_violation_s.has_value());
  CHECK(*v.first_violation_s == Approx(0.08));
  CHECK(v.reason.find("reason=tilt") != std::string::npos);
  CHECK(v.reason.find("t_fall_s=0.08") != std::string::npos);
}

TEST_CASE("Tilt exactly at the threshold is not a fall (closed set, 0 passes)") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  Run(m, 3, 0.01, [](int, Truth& tr) { tr.tilt_rad = 0.785398; });
  CHECK_FALSE(m.fallen());
  CHECK(m.GetVerdict().worst_margin == Approx(0.0).margin(1e-15));
  CHECK(m.GetVerdict().passed);
}

TEST_CASE("COM height below 0.6 z0 is a fall with reason height") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  Run(m, 10, 0.01, [](int k, Truth& tr) { tr.com_height_m = test::kZ0 - 0.02 * k; });
  // 0.6·0.256 = 0.1536: z(k=5) = 0.156 passes, z(k=6) = 0.136 falls.
  CHECK(m.reason() == FallMonitor::Reason::kHeight);
  CHECK(*m.t_fall_s() == Approx(0.06));
  CHECK(m.margins_at_fall()[1] == Approx((0.136 - 0.1536) / (0.4 * 0.256)).margin(1e-9));
}

TEST_CASE("Support lost for longer than the flight time: t_fall at the start of the window") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  // Unsupported from k = 3 (t = 0.024): elapsed 0.048 at k = 9 (still ok), 0.056 at k = 10.
  Run(m, 20, 0.008, [](int k, Truth& tr) {
    if (k >= 3) tr.zmp_valid = false;
  });
  CHECK(m.reason() == FallMonitor::Reason::kSupportLost);
  CHECK(*m.t_fall_s() == Approx(0.024));
  CHECK(m.GetVerdict().n_samples == 11);
  CHECK(m.margins_at_fall()[2] == Approx(1.0 - 0.056 / 0.05).margin(1e-9));
}

TEST_CASE("Short support losses and g_eff <= 0 bursts shorter than t_flight are not falls") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  Run(m, 40, 0.008, [](int k, Truth& tr) {
    if (k % 10 < 6) tr.g_eff_mps2 = -1.0;  // 6 samples: elapsed 0.040 < 0.05, then recovers
  });
  CHECK_FALSE(m.fallen());
  CHECK(m.GetVerdict().worst_margin == Approx(1.0 - 0.040 / 0.05).margin(1e-9));
}

TEST_CASE("g_eff <= 0 (flight) or no foot in contact count as support lost") {
  FallMonitor flight(FallRequirement(), RobotSpec{});
  Run(flight, 20, 0.01, [](int k, Truth& tr) {
    if (k >= 2) tr.g_eff_mps2 = 0.0;
  });
  CHECK(flight.reason() == FallMonitor::Reason::kSupportLost);
  CHECK(*flight.t_fall_s() == Approx(0.02));
  FallMonitor nofoot(FallRequirement(), RobotSpec{});
  Run(nofoot, 20, 0.01, [](int k, Truth& tr) {
    if (k >= 5) tr.feet[0].in_contact = false;
  });
  CHECK(nofoot.reason() == FallMonitor::Reason::kSupportLost);
  CHECK(*nofoot.t_fall_s() == Approx(0.05));
}

TEST_CASE("Non-foot contact is debounced: one sample is not a fall, a lasting one is") {
  FallMonitor single(FallRequirement(), RobotSpec{});
  Run(single, 10, 0.008, [](int k, Truth& tr) { tr.non_foot_contact = (k == 4 || k == 6); });
  CHECK_FALSE(single.fallen());
  CHECK(single.GetVerdict().worst_margin == Approx(0.0).margin(1e-15));  // pending, not violated

  FallMonitor lasting(FallRequirement(), RobotSpec{});
  Run(lasting, 10, 0.008, [](int k, Truth& tr) { tr.non_foot_contact = k >= 4; });
  CHECK(lasting.reason() == FallMonitor::Reason::kBodyContact);
  CHECK(*lasting.t_fall_s() == Approx(0.032));  // start of the window, latched at k = 5
  CHECK(lasting.GetVerdict().n_samples == 6);

  // At a fine sampling period two samples are not enough: 5 ms are also needed.
  FallMonitor fine(FallRequirement(), RobotSpec{});
  Run(fine, 20, 0.0012, [](int k, Truth& tr) { tr.non_foot_contact = k >= 4; });
  CHECK(fine.reason() == FallMonitor::Reason::kBodyContact);
  CHECK(*fine.t_fall_s() == Approx(0.0048));
  CHECK(fine.GetVerdict().n_samples == 10);  // latched at k = 9 (span 6 ms; 4.8 ms at k = 8)
}

TEST_CASE("A non-finite state is a fall with reason non_finite and an undefined sample") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  Run(m, 10, 0.01, [](int k, Truth& tr) {
    if (k == 3) tr.com_vel_W.x() = std::nan("");
  });
  CHECK(m.reason() == FallMonitor::Reason::kNonFinite);
  CHECK(*m.t_fall_s() == Approx(0.03));
  const Verdict v = m.GetVerdict();
  CHECK_FALSE(v.passed);
  CHECK(v.n_samples == 3);
  CHECK(v.undefined_duration_s == Approx(0.01));
  CHECK(v.reason.find("non_finite") != std::string::npos);
}

TEST_CASE("fall_predicted is the first time the capture margin is negative, with the lead time") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  // An outward ICP (beyond the −0.015 lateral CoP limit) from k = 2, a tilt fall at k = 6.
  Run(m, 10, 0.01, [](int k, Truth& tr) {
    if (k >= 2) tr.com_vel_W.y() = -0.2;
    if (k >= 6) tr.tilt_rad = 1.0;
  });
  REQUIRE(m.fall_predicted_s().has_value());
  CHECK(*m.fall_predicted_s() == Approx(0.02));
  CHECK(*m.t_fall_s() == Approx(0.06));
  const std::string reason = m.GetVerdict().reason;
  CHECK(reason.find("fall_predicted_s=0.02") != std::string::npos);
  CHECK(reason.find("lead_time_s=0.04") != std::string::npos);
}

TEST_CASE("Fall thresholds come from the requirement") {
  Requirement r = FallRequirement();
  r.params.Get<FallParameters>().fall_tilt_max_rad = 0.5;
  FallMonitor m(r, RobotSpec{});
  Run(m, 3, 0.01, [](int k, Truth& tr) { tr.tilt_rad = k == 2 ? 0.6 : 0.0; });
  CHECK(m.reason() == FallMonitor::Reason::kTilt);
  CHECK(m.GetVerdict().reason.find("tilt_max_rad=0.5") != std::string::npos);
}

TEST_CASE("A sample without a pendulum constant makes no prediction and does not throw") {
  FallMonitor m(FallRequirement(), RobotSpec{});
  Run(m, 3, 0.01, [](int, Truth& tr) {
    tr.omega0_radps = 0.0;
    tr.com_vel_W.y() = -0.2;
  });
  CHECK_FALSE(m.fallen());
  CHECK_FALSE(m.fall_predicted_s().has_value());
}
