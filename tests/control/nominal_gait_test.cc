// src/control/nominal_gait: Eq. (2a)–(2f), TV-1 and TV-2 of docs/controller.md §11.
#include <catch2/catch.hpp>

#include "control/control_test_util.h"
#include "control/nominal_gait.h"
#include "core/lipm.h"

using namespace gaitproof;
using namespace gaitproof::control;
using namespace gaitproof::control::testing;

TEST_CASE("Derived GTX-III gait constants match docs/controller.md §10", "[nominal]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  CHECK(g.C == Approx(6.190340257).margin(1e-9));
  CHECK(g.tau0 == Approx(0.4).margin(1e-12));
  CHECK(g.alpha == Approx(0.008347746).margin(1e-9));
  CHECK(g.phi == Approx(0.052411004).margin(1e-9));
  CHECK(g.vy_max == Approx(0.028863872).margin(1e-9));
}

TEST_CASE("TV-1: nominal exchange state s and tau, Eq. (2a)-(2f)", "[nominal][tv1]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  struct Row {
    double vx, vy;
    Side side;
    double zeta, tau, sx, dsx, sy, dsy;
  };
  const Side R = Side::kRight, L = Side::kLeft;
  const Row rows[] = {
      {0, 0, R, 0.05, 0.4, 0, 0, 0.05, 0.305173},
      {0, 0, L, 0.05, 0.4, 0, 0, -0.05, -0.305173},
      {0.0625, 0, R, 0.05, 0.4, 0.025, 0.156962, 0.05, 0.305173},
      {0.125, 0, L, 0.05, 0.4, 0.05, 0.313923, -0.05, -0.305173},
      {0, 0.014432, R, 0.0625, 0.436459, 0, 0, 0.0625, 0.383430},
      {0, 0.014432, L, 0.0625, 0.436459, 0, 0, -0.05, -0.305173},
      {0, 0.028864, R, 0.075, 0.466135, 0, 0, 0.075, 0.461391},
      {0.0625, -0.014432, L, 0.0625, 0.436459, 0.031411, 0.196202, -0.0625, -0.383430},
      {0.0625, -0.014432, R, 0.0625, 0.436459, 0.031411, 0.196202, 0.05, 0.305173},
      {-0.0625, 0, R, 0.05, 0.4, -0.025, -0.156962, 0.05, 0.305173},
  };
  for (const Row& r : rows) {
    INFO("v = (" << r.vx << ", " << r.vy << "), support " << SideName(r.side));
    const NominalGait n = ComputeNominalGait(g, Cmd(r.vx, r.vy), r.side);
    CHECK(n.zeta_m == Approx(r.zeta).margin(kTvTol));
    CHECK(n.tau_s == Approx(r.tau).margin(kTvTol));
    CHECK(n.step_time_s == Approx(2.0 * n.tau_s).margin(1e-15));
    CHECK(n.exchange.x.x == Approx(r.sx).margin(kTvTol));
    CHECK(n.exchange.x.v == Approx(r.dsx).margin(kTvTol));
    CHECK(n.exchange.y.x == Approx(r.sy).margin(kTvTol));
    CHECK(n.exchange.y.v == Approx(r.dsy).margin(kTvTol));
  }
  CHECK(ComputeNominalGait(g, Cmd(0, 0.014432), R).step_time_s == Approx(0.872919).margin(kTvTol));
}

TEST_CASE("Eq. (2e) uses |v_y| and the command is limited to the gait's domain", "[nominal]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  CHECK(LeadingExchangeDistance(g, -0.5 * g.vy_max) == Approx(0.0625).margin(1e-12));
  CHECK(LeadingExchangeDistance(g, 0.5 * g.vy_max) == Approx(0.0625).margin(1e-12));
  const VelocityCommand lim = LimitVelocity(g, Cmd(1.0, -1.0, 5.0));
  CHECK(lim.vx_mps == g.vx_max);
  CHECK(lim.vy_mps == -g.vy_max);
  CHECK(lim.vyaw_radps == g.vyaw_max);
  CHECK(ComputeNominalGait(g, Cmd(0, -1.0), Side::kLeft).zeta_m == Approx(g.delta).margin(1e-12));
  CHECK(IsLeadingStep(Cmd(0, 0.01), Side::kRight));
  CHECK_FALSE(IsLeadingStep(Cmd(0, 0.01), Side::kLeft));
  CHECK_FALSE(IsLeadingStep(Cmd(0, 0.0), Side::kRight));
}

TEST_CASE("Nominal footstep: L_x = 2 s_x, widths 2 zeta / 2 beta (section 4)", "[nominal]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  const VelocityCommand v = Cmd(0.0625, 0.5 * g.vy_max);
  const NominalGait lead = ComputeNominalGait(g, v, Side::kRight);
  const Vec2 L_lead = FootPlacement(g, Side::kRight, lead.tau_s, lead.exchange);
  CHECK(L_lead.x() == Approx(2.0 * lead.exchange.x.x).margin(1e-12));
  CHECK(L_lead.y() == Approx(2.0 * lead.zeta_m).margin(1e-12));
  const NominalGait close = ComputeNominalGait(g, v, Side::kLeft);
  const Vec2 L_close = FootPlacement(g, Side::kLeft, close.tau_s, close.exchange);
  CHECK(L_close.y() == Approx(-2.0 * g.beta).margin(1e-12));
}

TEST_CASE("TV-2: nominal start-of-step state", "[nominal][tv2]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  const AxisPair c0 = NominalStartState(g, Cmd(0.0625, 0), Side::kRight);
  CHECK(c0.x.x == Approx(-0.025).margin(1e-9));
  CHECK(c0.x.v == Approx(0.156961536).margin(1e-9));
  CHECK(c0.y.x == Approx(0.05).margin(1e-9));
  CHECK(c0.y.v == Approx(-0.305172796).margin(1e-9));
  const auto t_reach = lipm::TimeToLocation(c0.y, 0.0, g.C, 0.05);
  REQUIRE(t_reach.has_value());
  CHECK(*t_reach == Approx(0.8).margin(kTvTol));
  const auto t_apex = lipm::TimeToApex(c0.y, 0.0, g.C);
  REQUIRE(t_apex.has_value());
  CHECK(*t_apex == Approx(0.4).margin(kTvTol));
  // The mirror image with the left foot supporting.
  const AxisPair c0l = NominalStartState(g, Cmd(0.0625, 0), Side::kLeft);
  CHECK(c0l.y.x == Approx(-0.05).margin(1e-9));
  CHECK(c0l.y.v == Approx(0.305172796).margin(1e-9));
  // Walking left, the right-support phase follows the closing (left-support) step at β ...
  const AxisPair lead = NominalStartState(g, Cmd(0, 0.5 * g.vy_max), Side::kRight);
  CHECK(lead.y.x == Approx(g.beta).margin(1e-12));
  // ... and the left-support phase follows the leading step at ζ.
  const AxisPair close = NominalStartState(g, Cmd(0, 0.5 * g.vy_max), Side::kLeft);
  CHECK(close.y.x == Approx(-0.0625).margin(1e-6));
}

TEST_CASE("Turning: yaw only on the opening step (section 7)", "[nominal]") {
  const GaitParameters g = DeriveGait(DefaultSpec());
  const VelocityCommand left_turn = Cmd(0, 0, 0.5 * g.vyaw_max);
  CHECK(NominalStepYaw(g, left_turn, Side::kRight) == Approx(0.5 * g.gamma).margin(1e-12));
  CHECK(NominalStepYaw(g, left_turn, Side::kLeft) == 0.0);
  const VelocityCommand right_turn = Cmd(0, 0, -g.vyaw_max);
  CHECK(NominalStepYaw(g, right_turn, Side::kLeft) == Approx(-g.gamma).margin(1e-12));
  CHECK(NominalStepYaw(g, right_turn, Side::kRight) == 0.0);
  CHECK(NominalStepYaw(g, Cmd(0.05, 0), Side::kRight) == 0.0);
}
