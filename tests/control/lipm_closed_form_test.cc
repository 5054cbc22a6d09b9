// src/core/lipm.h: the closed-form LIPM helpers the controller is built on (TV-8, TV-9, TV-10).
#include <catch2/catch.hpp>

#include <cmath>

#include "control/control_test_util.h"
#include "core/lipm.h"

using namespace gaitproof;
using gaitproof::control::testing::kTvTol;

namespace {
constexpr double kC = 6.190340;
}

TEST_CASE("TV-9: closed form S2 and time to a location", "[lipm][tv9]") {
  const lipm::AxisState s0{0.02, 0.1};
  const lipm::AxisState a = lipm::Propagate(s0, 0.0, kC, 0.3);
  CHECK(a.x == Approx(0.116087).margin(kTvTol));
  CHECK(a.v == Approx(0.714899).margin(kTvTol));
  const lipm::AxisState b = lipm::Propagate(s0, 0.01, kC, 0.3);
  CHECK(b.x == Approx(0.093280).margin(kTvTol));
  CHECK(b.v == Approx(0.521482).margin(kTvTol));

  const auto t = lipm::TimeToLocation({0.02, -0.2}, 0.0, kC, 0.05);
  REQUIRE(t.has_value());
  CHECK(*t == Approx(-0.114201).margin(kTvTol));  // the crossing is in the past
  // Forward time: reaching the location is consistent with Propagate.
  const auto t_fwd = lipm::TimeToLocation({0.02, 0.2}, 0.0, kC, 0.05);
  REQUIRE(t_fwd.has_value());
  REQUIRE(*t_fwd > 0.0);
  CHECK(lipm::Propagate({0.02, 0.2}, 0.0, kC, *t_fwd).x == Approx(0.05).margin(1e-12));
}

TEST_CASE("TimeToLocation reports no solution and TimeToApex finds the apex", "[lipm]") {
  // Turns back at |x| = sqrt(x0² − v0²/C²) = 0.0284 before reaching 0.02.
  CHECK_FALSE(lipm::TimeToLocation({0.03, -0.06}, 0.0, kC, 0.02).has_value());
  // c1 = 0: the CoM converges onto the pivot and never comes back.
  CHECK_FALSE(lipm::TimeToLocation({0.03, -0.03 * kC}, 0.0, kC, 0.05).has_value());
  const auto t_apex = lipm::TimeToApex({0.05, -0.305172796}, 0.0, kC);
  REQUIRE(t_apex.has_value());
  CHECK(*t_apex == Approx(0.4).margin(kTvTol));
  CHECK(lipm::Propagate({0.05, -0.305172796}, 0.0, kC, *t_apex).v == Approx(0.0).margin(1e-9));
  CHECK_FALSE(lipm::TimeToApex({0.01, 0.2}, 0.0, kC).has_value());  // passes over the pivot
}

TEST_CASE("TV-7: the consistent lateral ZMP reaches s_y, the transcribed one does not",
          "[lipm][tv7]") {
  const lipm::AxisState y0{0.03, -0.1};
  const double s_y = 0.05, T = 0.5;
  const double z = lipm::ZmpToReach(y0, kC, s_y, T);
  CHECK(z == Approx(0.0103275).margin(1e-7));
  CHECK(lipm::Propagate(y0, z, kC, T).x == Approx(0.0500000).margin(1e-7));

  // The published/transcribed expression (thesis Eq. 3.22, HEBI, OP3), written out here only
  // to show that its sign is wrong for c̈ = C²(c − Z).
  const double e = std::exp(kC * T), e2 = e * e;
  const double z_transcribed =
      (2.0 * kC * s_y * e - kC * y0.x * (1.0 + e2) + y0.v * (1.0 - e2)) / (kC * (e2 - 2.0 * e + 1.0));
  CHECK(z_transcribed == Approx(-0.0103275).margin(1e-7));
  CHECK(z_transcribed == Approx(-z).margin(1e-12));
  const double y_transcribed = lipm::Propagate(y0, z_transcribed, kC, T).x;
  CHECK(y_transcribed == Approx(0.2580).margin(5e-4));
  CHECK(std::abs(y_transcribed - s_y) > 0.1);
}

TEST_CASE("TV-8: Eq. (S9) solved back gives xi(T) = xi_d", "[lipm][tv8]") {
  struct Row { double xi_d, xi, T, p; };
  const Row rows[] = {{0.05, 0.03, 0.4, 0.02816433},
                      {0.05, 0.05, 0.4, 0.05},
                      {0.0, 0.01, 0.2, 0.01408339},
                      {0.1, 0.02, 0.8, 0.01943059}};
  for (const Row& r : rows) {
    const double p = lipm::CapturePointZmp(r.xi, r.xi_d, kC, r.T);
    CHECK(p == Approx(r.p).margin(1e-8));
    CHECK(p + (r.xi - p) * std::exp(kC * r.T) == Approx(r.xi_d).margin(1e-9));
    // The same through the pendulum: the capture point of the propagated state.
    const lipm::AxisState s0{r.xi - 0.1 / kC, 0.1};  // any state with capture point ξ
    CHECK(lipm::CapturePoint(lipm::Propagate(s0, p, kC, r.T), kC) == Approx(r.xi_d).margin(1e-9));
  }
}

TEST_CASE("TV-10: support-exchange frame change with yaw", "[lipm][tv10]") {
  const lipm::PlanarState end{Vec2(0.025, 0.05), Vec2(0.156962, 0.305173)};
  const lipm::PlanarState n = lipm::ChangeSupportFrame(end, Vec2(0.05, 0.1), 0.2);
  CHECK(n.pos.x() == Approx(-0.034435).margin(kTvTol));
  CHECK(n.pos.y() == Approx(-0.044037).margin(kTvTol));
  CHECK(n.vel.x() == Approx(0.214462).margin(kTvTol));
  CHECK(n.vel.y() == Approx(0.267906).margin(kTvTol));
  // Without yaw the new state is c' − L (§5.6, "in the pure model: pos = −F").
  const lipm::PlanarState m = lipm::ChangeSupportFrame(end, Vec2(0.05, 0.1), 0.0);
  CHECK(m.pos.x() == Approx(-0.025).margin(1e-12));
  CHECK(m.pos.y() == Approx(-0.05).margin(1e-12));
  CHECK(m.vel.y() == Approx(0.305173).margin(1e-12));
}
