// Tests of the exact LIPM plant (plants/lipm/lipm_plant.h) against analytic oracles.
//
// Tolerances: CVODE against the closed form restarted at every segment: 1e-9 m in position and
// 1e-8 m/s in velocity. Closed-form plant against the test's own piecewise solution: 1e-12.
// The docs/controller.md §11 test vectors are given to 6 decimals: 1e-6.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/lipm.h"
#include "core/robot_spec.h"
#include "control/controller.h"
#include "plants/lipm/lipm_plant.h"

using namespace gaitproof;

namespace {

constexpr double kDt = 0.008;          // control period of the campaigns [s]
constexpr double kSegmentTolM = 1e-9;  // CVODE vs closed form per segment [m]
constexpr double kSegmentTolMps = 1e-8;
constexpr double kExactTol = 1e-12;    // closed-form plant vs the test's closed form
constexpr double kVectorTol = 1e-6;    // docs/controller.md §11 vectors (6 decimals)

RobotSpec Spec() { return LoadRobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml"); }
double Omega(const RobotSpec& s) { return std::sqrt(s.gravity_mps2 / s.com_height_m); }

LipmOptions Options(const std::string& integrator) {
  LipmOptions o;
  o.integrator = integrator;
  return o;
}

StepCommand Hold(Side support, Vec2 zmp_A = Vec2(0.0, 0.0), double dT = 10.0) {
  StepCommand c;
  c.support = support;
  c.zmp_A = zmp_A;
  c.time_to_touchdown_s = dT;
  return c;
}

InitialState Start(Vec2 com_A, Vec2 vel_A, Side support = Side::kRight) {
  InitialState s;
  s.support = support;
  s.com_A = com_A;
  s.com_vel_A = vel_A;
  return s;
}

// The test's own closed form for c̈ = w2 (c − p) + a: the pendulum about the shifted pivot
// p − a/w2 (a different route from the plant's forced-response form), or ballistic for w2 = 0.
struct Planar {
  Vec2 c;
  Vec2 v;
};
Planar Reference(const Planar& s, const Vec2& p, const Vec2& a, double w2, double t) {
  if (w2 <= 0.0) return {s.c + s.v * t + 0.5 * a * t * t, s.v + a * t};
  const double w = std::sqrt(w2);
  const Vec2 q = p - a / w2;
  const lipm::AxisState x = lipm::Propagate({s.c.x(), s.v.x()}, q.x(), w, t);
  const lipm::AxisState y = lipm::Propagate({s.c.y(), s.v.y()}, q.y(), w, t);
  return {Vec2(x.x, y.x), Vec2(x.v, y.v)};
}

Planar StateW(const Truth& t) {
  return {Vec2(t.com_W.x(), t.com_W.y()), Vec2(t.com_vel_W.x(), t.com_vel_W.y())};
}

double MaxDiff(const Vec2& a, const Vec2& b) { return (a - b).cwiseAbs().maxCoeff(); }

// A pseudo-random number in [-1, 1) from a linear congruential sequence (test input only).
struct Lcg {
  unsigned s{12345u};
  double Next() {
    s = s * 1664525u + 1013904223u;
    return static_cast<double>(s >> 8) / 16777216.0 * 2.0 - 1.0;
  }
};

// A stabilising ZMP for standing on one foot: p = 1.5 ξ + a little noise, so that every tick
// has a new pivot (ξ̇ = −0.5 ω ξ keeps the state bounded) and stays inside the sole.
Vec2 StandingZmp(const Feedback& fb, double omega, Lcg& rng) {
  const Vec2 xi = fb.com_A + fb.com_vel_A / omega;
  const double u = rng.Next();
  return Vec2(std::clamp(1.5 * xi.x() + 0.005 * u, -0.03, 0.03),
              std::clamp(1.5 * xi.y() - 0.005 * u, -0.03, 0.03));
}

}  // namespace

TEST_CASE("ARKODE (the default) and CVODE match the closed form restarted at every 8 ms segment to 1e-9 m") {
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  LipmOptions opt;  // defaults
  SECTION("defaults (arkode_erk)") { REQUIRE(opt.integrator == "arkode_erk"); }
  SECTION("cvode (adams, fixed point)") { opt.integrator = "cvode"; }
  SECTION("cvode, adams, newton") {
    opt.integrator = "cvode";
    opt.nonlinear_solver = "newton";
  }
  SECTION("cvode, bdf, newton, rtol 1e-9") {
    opt.integrator = "cvode";
    opt.cvode_method = "bdf";
    opt.nonlinear_solver = "newton";
    opt.max_order = 5;
    opt.rtol = 1e-9;
    opt.atol = 1e-11;
  }
  SECTION("cvode, adams, no step reuse") {
    opt.integrator = "cvode";
    opt.reuse_step_size = false;
  }
  auto plant = MakeLipmPlant(spec, opt);
  plant->Reset(Start(Vec2(0.01, 0.02), Vec2(0.05, -0.1)), RandomStream());
  Lcg rng;
  double worst_m = 0.0, worst_mps = 0.0;
  const int ticks = 250;
  for (int k = 0; k < ticks; ++k) {
    const Planar before = StateW(plant->GetTruth());
    const Feedback fb = plant->GetFeedback();
    plant->Advance(Hold(fb.support, StandingZmp(fb, w, rng)), kDt);
    const Truth& t = plant->GetTruth();
    REQUIRE(t.solver == SolverStatus::kOk);
    const Planar ref = Reference(before, t.zmp_W, Vec2(0, 0), w * w, kDt);
    worst_m = std::max(worst_m, MaxDiff(ref.c, StateW(t).c));
    worst_mps = std::max(worst_mps, MaxDiff(ref.v, StateW(t).v));
  }
  INFO("worst per-segment error " << worst_m << " m, " << worst_mps << " m/s");
  CHECK(worst_m < kSegmentTolM);
  CHECK(worst_mps < kSegmentTolMps);
  const PlantCounters n = plant->Counters();
  CHECK(n.reinitialisations >= ticks - 1);  // the pivot changed on (nearly) every tick
  CHECK(n.integrator_steps >= ticks);
  CHECK(n.rhs_evaluations > n.integrator_steps);
}

TEST_CASE("A loose CVODE tolerance is caught by the per-segment comparison") {
  // The comparison above can fail: with rtol 1e-4 the same run with CVODE misses 1e-9 m. ARKODE
  // takes one Dormand-Prince step per 8 ms segment whatever the tolerance, and that step alone
  // is within 7.4e-14 m here at rtol 1e-4, so a loose tolerance does not show on it.
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  LipmOptions opt;
  opt.integrator = "cvode";
  opt.rtol = 1e-4;
  opt.atol = 1e-6;
  auto plant = MakeLipmPlant(spec, opt);
  plant->Reset(Start(Vec2(0.01, 0.02), Vec2(0.05, -0.1)), RandomStream());
  Lcg rng;
  double worst_m = 0.0;
  for (int k = 0; k < 50; ++k) {
    const Planar before = StateW(plant->GetTruth());
    const Feedback fb = plant->GetFeedback();
    plant->Advance(Hold(fb.support, StandingZmp(fb, w, rng)), kDt);
    REQUIRE(plant->GetTruth().solver == SolverStatus::kOk);
    const Planar ref = Reference(before, plant->GetTruth().zmp_W, Vec2(0, 0), w * w, kDt);
    worst_m = std::max(worst_m, MaxDiff(ref.c, StateW(plant->GetTruth()).c));
  }
  INFO("worst per-segment error " << worst_m << " m");
  CHECK(worst_m > kSegmentTolM);
}

TEST_CASE("TV-9: the closed form S2 through the plant") {
  const RobotSpec spec = Spec();
  for (const char* integrator : {"cvode", "arkode_erk", "closed_form"}) {
    INFO(integrator);
    auto plant = MakeLipmPlant(spec, Options(integrator));
    // x axis: p = 0; y axis: p = 0.01; both from (0.02, 0.1).
    plant->Reset(Start(Vec2(0.02, 0.02), Vec2(0.1, 0.1)), RandomStream());
    for (int k = 0; k < 30; ++k) plant->Advance(Hold(Side::kRight, Vec2(0.0, 0.01)), 0.01);
    const Feedback fb = plant->GetFeedback();
    CHECK(fb.t_s == Approx(0.3));
    CHECK(fb.com_A.x() == Approx(0.116087).margin(kVectorTol));
    CHECK(fb.com_vel_A.x() == Approx(0.714899).margin(kVectorTol));
    CHECK(fb.com_A.y() == Approx(0.093280).margin(kVectorTol));
    CHECK(fb.com_vel_A.y() == Approx(0.521482).margin(kVectorTol));
  }
}

TEST_CASE("An impulse J = F d gives the exact pendulum response and dv -> J/m as d -> 0") {
  const RobotSpec spec = Spec();
  const double w = Omega(spec), m = spec.mass_kg;
  const double F = 20.0;  // N, along x
  for (const char* integrator : {"cvode", "arkode_erk", "closed_form"}) {
    INFO(integrator);
    double previous_gap = std::numeric_limits<double>::infinity();
    for (double d : {0.05, 0.01, 0.001}) {
      INFO("duration " << d);
      const double t_push = 0.0123;  // mid-tick
      const InitialState s0 = Start(Vec2(0.02, -0.01), Vec2(0.05, 0.0));
      auto pushed = MakeLipmPlant(spec, Options(integrator));
      auto free = MakeLipmPlant(spec, Options(integrator));
      pushed->Reset(s0, RandomStream());
      free->Reset(s0, RandomStream());
      pushed->AddPush(Push{t_push, d, Vec3(F, 0.0, 0.0)});
      const int ticks = static_cast<int>(std::ceil((t_push + d) / kDt)) + 1;
      for (int k = 0; k < ticks; ++k) {
        pushed->Advance(Hold(Side::kRight), kDt);
        free->Advance(Hold(Side::kRight), kDt);
      }
      const double t_end = pushed->GetTruth().t_s;
      // Exact: the push adds (F/m) sinh(w d)/w of velocity at its end, which then evolves
      // with the pendulum: Δv(t) = (F/m)/w [sinh(w (t − t0)) − sinh(w (t − t0 − d))].
      const double a = F / m;
      const double dv_exact =
          a / w * (std::sinh(w * (t_end - t_push)) - std::sinh(w * (t_end - t_push - d)));
      const double dv = pushed->GetTruth().com_vel_W.x() - free->GetTruth().com_vel_W.x();
      CHECK(dv == Approx(dv_exact).margin(kSegmentTolMps));
      CHECK(pushed->GetTruth().com_vel_W.y() ==
            Approx(free->GetTruth().com_vel_W.y()).margin(kSegmentTolMps));
      // Right at the end of the push the velocity change is (J/m) sinh(w d)/(w d) -> J/m.
      const double J = F * d;
      const double dv_at_end = a * std::sinh(w * d) / w;
      CHECK(dv_at_end / (J / m) - 1.0 == Approx((w * d) * (w * d) / 6.0).epsilon(0.01));
      const double gap = std::abs(dv_at_end - J / m) / (J / m);
      CHECK(gap < previous_gap);
      previous_gap = gap;
    }
    CHECK(previous_gap < 1e-5);  // 1 ms push: within 1e-5 of J/m
  }
}

TEST_CASE("A vertical push changes g_eff and the horizontal divergence rate, g_eff <= 0 is flight") {
  const RobotSpec spec = Spec();
  const double m = spec.mass_kg, z0 = spec.com_height_m, g = spec.gravity_mps2;
  const std::string integrator = GENERATE(as<std::string>{}, "cvode", "arkode_erk", "closed_form");
  INFO(integrator);
  {
    SECTION("upward push: slower divergence") {
      const double Fz = 24.0;  // N up
      const double g_eff = g - Fz / m;
      auto plant = MakeLipmPlant(spec, Options(integrator));
      plant->Reset(Start(Vec2(0.01, 0.0), Vec2(0.0, 0.0)), RandomStream());
      plant->AddPush(Push{0.0, 0.2, Vec3(0.0, 0.0, Fz)});
      for (int k = 0; k < 25; ++k) plant->Advance(Hold(Side::kRight), kDt);  // 0.2 s
      const Truth& t = plant->GetTruth();
      CHECK(t.g_eff_mps2 == Approx(g_eff));
      CHECK(t.zmp_valid);
      const double w_eff = std::sqrt(g_eff / z0);
      CHECK(t.com_W.x() == Approx(0.01 * std::cosh(w_eff * 0.2)).margin(kSegmentTolM));
      CHECK(t.com_vel_W.x() == Approx(0.01 * w_eff * std::sinh(w_eff * 0.2)).margin(kSegmentTolMps));
      const double w = std::sqrt(g / z0);
      CHECK(t.com_W.x() < 0.01 * std::cosh(w * 0.2) - 1e-3);  // not the unpushed rate
      CHECK(t.omega0_radps == Approx(w));                   // the nominal ω0 for the monitors
      plant->Advance(Hold(Side::kRight), kDt);  // push over
      CHECK(plant->GetTruth().g_eff_mps2 == Approx(g));
    }
    SECTION("downward push: faster divergence") {
      auto plant = MakeLipmPlant(spec, Options(integrator));
      plant->Reset(Start(Vec2(0.0, -0.01), Vec2(0.0, 0.0)), RandomStream());
      plant->AddPush(Push{0.0, 0.1, Vec3(0.0, 0.0, -30.0)});
      for (int k = 0; k < 12; ++k) plant->Advance(Hold(Side::kRight), 0.1 / 12);
      const double w_eff = std::sqrt((g + 30.0 / m) / z0);
      CHECK(plant->GetTruth().com_W.y() ==
            Approx(-0.01 * std::cosh(w_eff * 0.1)).margin(kSegmentTolM));
    }
    SECTION("lift beyond m g: flight, no pivot force, zmp invalid") {
      const double Fz = 60.0;  // > m g = 47.1 N
      auto plant = MakeLipmPlant(spec, Options(integrator));
      plant->Reset(Start(Vec2(0.02, 0.01), Vec2(0.1, -0.05)), RandomStream());
      plant->AddPush(Push{0.004, 0.05, Vec3(2.4, 0.0, Fz)});
      plant->Advance(Hold(Side::kRight), kDt);
      const Planar at_lift = Reference({Vec2(0.02, 0.01), Vec2(0.1, -0.05)}, Vec2(0, 0),
                                       Vec2(0, 0), g / z0, 0.004);
      const Planar flight = Reference(at_lift, Vec2(0, 0), Vec2(2.4 / m, 0.0), 0.0, 0.004);
      const Truth& t = plant->GetTruth();
      CHECK_FALSE(t.zmp_valid);
      CHECK(t.g_eff_mps2 == Approx(g - Fz / m));
      CHECK(t.g_eff_mps2 < 0.0);
      CHECK(t.solver == SolverStatus::kOk);
      CHECK(MaxDiff(StateW(t).c, flight.c) < kSegmentTolM);
      CHECK(MaxDiff(StateW(t).v, flight.v) < kSegmentTolMps);
    }
  }
}

TEST_CASE("The support exchange happens at exactly t + dT with the TV-10 frame change") {
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  const Vec2 L(0.05, 0.1);
  const double psi = 0.2;
  const std::string integrator = GENERATE(as<std::string>{}, "cvode", "arkode_erk", "closed_form");
  INFO(integrator);
  {
    auto plant = MakeLipmPlant(spec, Options(integrator));
    SECTION("TV-10 at the end of the interval") {
      // Start dT before the TV-10 pre-exchange state c' (pivot at the ankle), so that the
      // exchange at t + dT finds exactly c'.
      const double dT = 0.0037;
      const lipm::AxisState x = lipm::Propagate({0.025, 0.156962}, 0.0, w, -dT);
      const lipm::AxisState y = lipm::Propagate({0.05, 0.305173}, 0.0, w, -dT);
      plant->Reset(Start(Vec2(x.x, y.x), Vec2(x.v, y.v)), RandomStream());
      StepCommand c = Hold(Side::kRight, Vec2(0, 0), dT);
      c.step_A = L;
      c.step_yaw_rad = psi;
      plant->Advance(c, dT);
      const Feedback fb = plant->GetFeedback();
      CHECK(fb.support == Side::kLeft);
      CHECK(fb.step_count == 1);
      CHECK(fb.com_A.x() == Approx(-0.034435).margin(kVectorTol));
      CHECK(fb.com_A.y() == Approx(-0.044037).margin(kVectorTol));
      CHECK(fb.com_vel_A.x() == Approx(0.214462).margin(kVectorTol));
      CHECK(fb.com_vel_A.y() == Approx(0.267906).margin(kVectorTol));
      const Truth& t = plant->GetTruth();
      CHECK(t.support == Side::kLeft);
      CHECK(t.step_count == 1);
      CHECK(t.t_since_exchange_s == 0.0);
      const FootTruth& left = t.feet[FootIndex(Side::kLeft)];
      const FootTruth& right = t.feet[FootIndex(Side::kRight)];
      CHECK(left.in_contact);
      CHECK_FALSE(right.in_contact);
      CHECK(MaxDiff(left.pose.p_W, L) < kExactTol);
      CHECK(left.pose.yaw_rad == Approx(psi));
      CHECK(MaxDiff(right.pose.p_W, Vec2(0, 0)) == 0.0);  // keeps its last stance pose
      CHECK(MaxDiff(t.zmp_W, L) < kExactTol);            // pivot is the new ankle
    }
    SECTION("inside the interval: old pivot until t + dT, the new ankle after it") {
      const Planar s0{Vec2(0.01, 0.03), Vec2(0.12, 0.2)};
      plant->Reset(Start(s0.c, s0.v), RandomStream());
      const Vec2 zmp(0.01, -0.005);
      const double dT = 0.003;
      StepCommand c = Hold(Side::kRight, zmp, dT);
      c.step_A = L;
      c.step_yaw_rad = psi;
      plant->Advance(c, kDt);
      const Planar mid = Reference(s0, zmp, Vec2(0, 0), w * w, dT);
      const Planar end = Reference(mid, L, Vec2(0, 0), w * w, kDt - dT);
      const Truth& t = plant->GetTruth();
      CHECK(t.step_count == 1);
      CHECK(t.t_since_exchange_s == Approx(kDt - dT).margin(kExactTol));
      CHECK(MaxDiff(StateW(t).c, end.c) < kSegmentTolM);
      CHECK(MaxDiff(StateW(t).v, end.v) < kSegmentTolMps);
      // An exchange 1 µs late would move the COM by ≈ ω²|L|·1e-6·5e-3 ≈ 2e-8 m: detectable.
      const Planar late_mid = Reference(s0, zmp, Vec2(0, 0), w * w, dT + 1e-6);
      const Planar late = Reference(late_mid, L, Vec2(0, 0), w * w, kDt - dT - 1e-6);
      CHECK(MaxDiff(late.c, end.c) > 10.0 * kSegmentTolM);
      // Feedback is the same state in the new, yawed frame.
      const Feedback fb = plant->GetFeedback();
      CHECK(MaxDiff(fb.com_A, Rotate(-psi, StateW(t).c - L)) < kExactTol);
      CHECK(MaxDiff(fb.com_vel_A, Rotate(-psi, StateW(t).v)) < kExactTol);
    }
    SECTION("dT <= 0 exchanges at once; dT beyond the period does not exchange") {
      plant->Reset(Start(Vec2(0.0, 0.03), Vec2(0.0, 0.0)), RandomStream());
      StepCommand c = Hold(Side::kRight, Vec2(0.02, 0.0), 0.0081);
      plant->Advance(c, kDt);
      CHECK(plant->GetTruth().step_count == 0);
      CHECK(plant->GetTruth().support == Side::kRight);
      for (double dT : {0.0, -0.1}) {
        const Side before = plant->GetTruth().support;
        c = Hold(before, Vec2(0.02, 0.0), dT);
        c.step_A = Vec2(0.0, Lambda(before) * 0.1);
        plant->Advance(c, kDt);
        const Truth& t = plant->GetTruth();
        CHECK(t.support == Other(before));
        CHECK(t.t_since_exchange_s == Approx(kDt).margin(kExactTol));
        CHECK(MaxDiff(t.zmp_W, t.SupportFoot().pose.p_W) == 0.0);
        CHECK_FALSE(t.zmp_saturated);
      }
      CHECK(plant->GetTruth().step_count == 2);
    }
  }
}

TEST_CASE("A pivot commanded outside the sole is saturated to it and flagged") {
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  const FootSpec& f = spec.foot;
  for (const char* integrator : {"cvode", "arkode_erk", "closed_form"}) {
    INFO(integrator);
    auto plant = MakeLipmPlant(spec, Options(integrator));
    const Planar s0{Vec2(0.01, 0.02), Vec2(0.0, 0.0)};
    plant->Reset(Start(s0.c, s0.v), RandomStream());
    plant->Advance(Hold(Side::kRight, Vec2(0.2, -0.3)), kDt);
    Truth t = plant->GetTruth();
    CHECK(t.zmp_saturated);
    CHECK(MaxDiff(t.zmp_W, Vec2(f.x_front(), f.y_right())) == 0.0);
    const Planar ref = Reference(s0, Vec2(f.x_front(), f.y_right()), Vec2(0, 0), w * w, kDt);
    CHECK(MaxDiff(StateW(t).c, ref.c) < kSegmentTolM);

    plant->Advance(Hold(Side::kRight, Vec2(f.x_front(), f.y_left())), kDt);  // on the edge
    CHECK_FALSE(plant->GetTruth().zmp_saturated);

    // On a yawed foot the rectangle is the foot's own.
    StepCommand c = Hold(Side::kRight, Vec2(0, 0), 0.0);
    c.step_A = Vec2(0.02, 0.1);
    c.step_yaw_rad = 0.3;
    plant->Advance(c, kDt);
    plant->Advance(Hold(Side::kLeft, Vec2(-0.5, 0.5)), kDt);
    t = plant->GetTruth();
    CHECK(t.zmp_saturated);
    const Pose2& foot = t.SupportFoot().pose;
    CHECK(MaxDiff(t.zmp_W, foot.ToWorld(Vec2(f.x_back(), f.y_left()))) < kExactTol);
    plant->Advance(Hold(Side::kLeft, Vec2(0.01, -0.01)), kDt);
    CHECK_FALSE(plant->GetTruth().zmp_saturated);
    CHECK(MaxDiff(plant->GetTruth().zmp_W, foot.ToWorld(Vec2(0.01, -0.01))) < kExactTol);
  }
}

TEST_CASE("Overlapping pushes with edges inside and on tick boundaries match a piecewise solution") {
  const RobotSpec spec = Spec();
  const double m = spec.mass_kg;
  const std::vector<Push> pushes = {
      {0.0123, 0.02, Vec3(3.0, -2.0, 5.0)},    // [0.0123, 0.0323)
      {0.02, 0.04, Vec3(-4.0, 1.0, -10.0)},    // [0.02, 0.06), overlaps the first
      {0.024, 0.008, Vec3(0.0, 5.0, 20.0)},    // exactly one tick, [0.024, 0.032)
      {0.04, 0.0, Vec3(100.0, 100.0, 0.0)},    // zero duration: no effect
  };
  const Vec2 L(0.03, 0.09);
  const int exchange_tick = 3;          // tick [0.024, 0.032)
  const double exchange_dT = 0.0061;    // at 0.0301, inside three pushes
  const Planar s0{Vec2(0.005, 0.03), Vec2(0.05, -0.02)};
  for (const char* integrator : {"cvode", "arkode_erk", "closed_form"}) {
    INFO(integrator);
    const bool exact = std::string(integrator) == "closed_form";
    const double tol_m = exact ? kExactTol : kSegmentTolM;
    const double tol_mps = exact ? kExactTol : kSegmentTolMps;
    auto plant = MakeLipmPlant(spec, Options(integrator));
    plant->Reset(Start(s0.c, s0.v), RandomStream());
    for (const Push& p : pushes) plant->AddPush(p);
    Planar ref = s0;
    Pose2 support{Vec2(0, 0), 0.0};
    Side side = Side::kRight;
    double t = 0.0;
    for (int k = 0; k < 10; ++k) {
      ref = StateW(plant->GetTruth());  // restart the reference at every tick
      const Vec2 zmp(0.002 * k, -0.001 * k);
      StepCommand c = Hold(side, zmp, k == exchange_tick ? exchange_dT : 1.0);
      c.step_A = L;
      plant->Advance(c, kDt);
      // Reference: cut the tick at the exchange and at every push edge.
      std::vector<double> cuts = {t, t + kDt};
      if (k == exchange_tick) cuts.push_back(t + exchange_dT);
      for (const Push& p : pushes)
        for (double e : {p.t_start_s, p.t_start_s + p.duration_s})
          if (e > t && e < t + kDt) cuts.push_back(e);
      std::sort(cuts.begin(), cuts.end());
      Vec2 pivot = support.ToWorld(zmp);
      for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        if (k == exchange_tick && cuts[i] >= t + exchange_dT && side == Side::kRight) {
          support = Pose2{support.ToWorld(L), 0.0};
          side = Side::kLeft;
          pivot = support.p_W;
        }
        const double mid = 0.5 * (cuts[i] + cuts[i + 1]);
        Vec3 F(0, 0, 0);
        for (const Push& p : pushes)
          if (p.t_start_s <= mid && mid < p.t_start_s + p.duration_s) F += p.force_W;
        const double g_eff = spec.gravity_mps2 - F.z() / m;
        ref = Reference(ref, pivot, Vec2(F.x(), F.y()) / m, g_eff / spec.com_height_m,
                        cuts[i + 1] - cuts[i]);
      }
      t += kDt;
      const Truth& tr = plant->GetTruth();
      INFO("tick " << k);
      CHECK(tr.support == side);
      CHECK(MaxDiff(StateW(tr).c, ref.c) < tol_m);
      CHECK(MaxDiff(StateW(tr).v, ref.v) < tol_mps);
    }
    CHECK(plant->GetTruth().step_count == 1);
  }
}

namespace {

// A test-local stepping law (not the paper's controller): ZMP p = 1.5 ξ inside the sole, and
// every `step_time` a step to the predicted capture point plus a small offset, so the gait is
// stable and bounded and exchanges fall inside ticks.
struct SteppingLaw {
  double omega;
  double step_time{0.3937};
  double next_exchange_s{0.3937};
  std::int64_t seen_steps{0};

  StepCommand Update(const Feedback& fb) {
    if (fb.step_count != seen_steps) {
      seen_steps = fb.step_count;
      next_exchange_s += step_time;
    }
    const double lambda = Lambda(fb.support);
    const Vec2 xi = fb.com_A + fb.com_vel_A / omega;
    const Vec2 zmp(std::clamp(1.5 * xi.x(), -0.03, 0.03), std::clamp(1.5 * xi.y(), -0.03, 0.03));
    StepCommand c;
    c.support = fb.support;
    c.zmp_A = zmp;
    c.time_to_touchdown_s = next_exchange_s - fb.t_s;
    const double grow = std::exp(omega * std::max(c.time_to_touchdown_s, 0.0));
    c.step_A = zmp + (xi - zmp) * grow + Vec2(0.01, lambda * 0.02);
    c.step_yaw_rad = 0.05;
    return c;
  }
};

}  // namespace

TEST_CASE("cvode (and arkode_erk) and closed_form agree over a 5 s closed-loop run with steps") {
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  const std::string integrator = GENERATE(as<std::string>{}, "cvode", "arkode_erk");
  INFO(integrator);
  auto cv = MakeLipmPlant(spec, Options(integrator));
  auto cf = MakeLipmPlant(spec, Options("closed_form"));
  const InitialState s0 = Start(Vec2(0.0, 0.01), Vec2(0.05, 0.0));
  cv->Reset(s0, RandomStream());
  cf->Reset(s0, RandomStream());
  cv->AddPush(Push{1.0003, 0.05, Vec3(5.0, -5.0, 3.0)});
  cf->AddPush(Push{1.0003, 0.05, Vec3(5.0, -5.0, 3.0)});
  SteppingLaw law_cv{w}, law_cf{w};
  double worst_m = 0.0;
  const int ticks = 625;  // 5 s
  for (int k = 0; k < ticks; ++k) {
    cv->Advance(law_cv.Update(cv->GetFeedback()), kDt);
    cf->Advance(law_cf.Update(cf->GetFeedback()), kDt);
    REQUIRE(cv->GetTruth().solver == SolverStatus::kOk);
    REQUIRE(cv->GetTruth().step_count == cf->GetTruth().step_count);
    worst_m = std::max(worst_m, MaxDiff(StateW(cv->GetTruth()).c, StateW(cf->GetTruth()).c));
  }
  INFO("worst cvode − closed_form distance " << worst_m << " m");
  CHECK(cv->GetTruth().step_count >= 12);
  CHECK(worst_m < 1e-8);
  CHECK(cv->GetTruth().tilt_rad < 0.2);  // walked, did not fall
  const Truth& t = cv->GetTruth();
  CHECK(t.SupportFoot().pose.yaw_rad == Approx(0.05 * static_cast<double>(t.step_count)));
}

TEST_CASE("Numerical failure is a status, not an exception") {
  const RobotSpec spec = Spec();
  SECTION("a NaN command gives kNonFinite, the state freezes, the clock runs") {
    for (const char* integrator : {"cvode", "arkode_erk", "closed_form"}) {
      INFO(integrator);
      auto plant = MakeLipmPlant(spec, Options(integrator));
      plant->Reset(Start(Vec2(0.01, 0.02), Vec2(0.0, 0.0)), RandomStream());
      plant->Advance(Hold(Side::kRight), kDt);
      const Planar before = StateW(plant->GetTruth());
      StepCommand bad = Hold(Side::kRight, Vec2(std::nan(""), 0.0));
      REQUIRE_NOTHROW(plant->Advance(bad, kDt));
      CHECK(plant->GetTruth().solver == SolverStatus::kNonFinite);
      REQUIRE_NOTHROW(plant->Advance(Hold(Side::kRight), kDt));
      CHECK(plant->GetTruth().solver == SolverStatus::kNonFinite);
      CHECK(plant->GetTruth().t_s == Approx(3 * kDt));
      CHECK(MaxDiff(StateW(plant->GetTruth()).c, before.c) == 0.0);
      plant->Reset(Start(Vec2(0.01, 0.02), Vec2(0.0, 0.0)), RandomStream());
      CHECK(plant->GetTruth().solver == SolverStatus::kOk);
      StepCommand bad_dT = Hold(Side::kRight);
      bad_dT.time_to_touchdown_s = std::nan("");
      REQUIRE_NOTHROW(plant->Advance(bad_dT, kDt));
      CHECK(plant->GetTruth().solver == SolverStatus::kNonFinite);
    }
  }
  SECTION("a solver error flag (work limit) gives kFailure") {
    LipmOptions opt;
    opt.integrator = GENERATE(as<std::string>{}, "cvode", "arkode_erk");
    INFO(opt.integrator);
    opt.max_steps_per_segment = 1;
    opt.rtol = 1e-12;
    opt.atol = 1e-14;
    auto plant = MakeLipmPlant(spec, opt);
    plant->Reset(Start(Vec2(0.01, 0.02), Vec2(0.0, 0.0)), RandomStream());
    REQUIRE_NOTHROW(plant->Advance(Hold(Side::kRight, Vec2(0.01, 0.0)), kDt));
    CHECK(plant->GetTruth().solver == SolverStatus::kFailure);
    CHECK(MaxDiff(StateW(plant->GetTruth()).c, Vec2(0.01, 0.02)) == 0.0);
  }
}

TEST_CASE("The divergence guard freezes a fallen point mass") {
  const RobotSpec spec = Spec();
  LipmOptions opt;
  auto plant = MakeLipmPlant(spec, opt);
  plant->Reset(Start(Vec2(0.05, 0.0), Vec2(0.3, 0.0)), RandomStream());
  double last_distance = 0.0;
  int k = 0;
  for (; k < 500; ++k) {
    plant->Advance(Hold(Side::kRight), kDt);
    const double d = plant->GetTruth().com_W.head<2>().norm();
    if (d > opt.divergence_guard_m) break;
    last_distance = d;
  }
  REQUIRE(k < 500);
  CHECK(last_distance <= opt.divergence_guard_m);
  const Truth frozen = plant->GetTruth();
  CHECK(frozen.solver == SolverStatus::kOk);
  CHECK(frozen.tilt_rad > std::atan(opt.divergence_guard_m / spec.com_height_m));
  CHECK(frozen.tilt_rad > M_PI / 4.0);  // the fall monitor's 45° is crossed before the freeze
  for (int j = 0; j < 10; ++j) plant->Advance(Hold(Side::kRight), kDt);
  CHECK(plant->GetTruth().com_W == frozen.com_W);
  CHECK(plant->GetTruth().t_s == Approx(frozen.t_s + 10 * kDt));
}

TEST_CASE("Reset places the feet, clears pushes, and episodes replay bit for bit") {
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  for (const char* integrator : {"cvode", "arkode_erk", "closed_form"}) {
    INFO(integrator);
    auto plant = MakeLipmPlant(spec, Options(integrator));
    CHECK(plant->Name() == "lipm");
    CHECK(plant->FaultChannels() == std::vector<std::string>{"push.com"});
    for (Side s : {Side::kRight, Side::kLeft}) {
      plant->Reset(Start(Vec2(0.0, Lambda(s) * 0.05), Vec2(0, 0), s), RandomStream());
      const Truth& t = plant->GetTruth();
      CHECK(t.support == s);
      CHECK(t.SupportFoot().in_contact);
      CHECK(MaxDiff(t.SupportFoot().pose.p_W, Vec2(0, 0)) == 0.0);
      const FootTruth& other = t.feet[FootIndex(Other(s))];
      CHECK_FALSE(other.in_contact);
      CHECK(MaxDiff(other.pose.p_W, Vec2(0.0, Lambda(s) * 2.0 * spec.gait.beta_m)) == 0.0);
      CHECK(t.com_height_m == spec.com_height_m);
      CHECK(t.com_W.z() == spec.com_height_m);
      CHECK(t.zmp_valid);
      CHECK(t.step_count == 0);
      CHECK(t.t_s == 0.0);
      CHECK(t.tilt_rad == Approx(std::atan(0.05 / spec.com_height_m)));
    }
    auto run = [&](Plant& p, bool push) {
      p.Reset(Start(Vec2(0.0, 0.01), Vec2(0.05, 0.0)), RandomStream());
      if (push) p.AddPush(Push{0.3, 0.05, Vec3(4.0, 2.0, -5.0)});
      SteppingLaw law{w};
      std::vector<Vec3> trace;
      for (int k = 0; k < 125; ++k) {
        p.Advance(law.Update(p.GetFeedback()), kDt);
        trace.push_back(p.GetTruth().com_W);
      }
      return trace;
    };
    const std::vector<Vec3> first = run(*plant, true);
    const PlantCounters c1 = plant->Counters();
    const std::vector<Vec3> again = run(*plant, true);
    const PlantCounters c2 = plant->Counters();
    auto fresh = MakeLipmPlant(spec, Options(integrator));
    const std::vector<Vec3> other_plant = run(*fresh, true);
    CHECK(first == again);
    CHECK(first == other_plant);
    CHECK(c1.integrator_steps == c2.integrator_steps);  // counters are per episode
    CHECK(c1.reinitialisations == c2.reinitialisations);
    // The push of an earlier episode is gone after Reset.
    run(*plant, true);
    const std::vector<Vec3> unpushed = run(*plant, false);
    CHECK(unpushed != first);
    auto clean = MakeLipmPlant(spec, Options(integrator));
    CHECK(run(*clean, false) == unpushed);
  }
}

TEST_CASE("Misuse throws at the boundary") {
  const RobotSpec spec = Spec();
  auto plant = MakeLipmPlant(spec, LipmOptions{});
  plant->Reset(Start(Vec2(0, 0.02), Vec2(0, 0)), RandomStream());
  CHECK_THROWS_AS(plant->Advance(Hold(Side::kLeft), kDt), InputError);
  CHECK_THROWS_AS(plant->Advance(Hold(Side::kRight), 0.0), InputError);
  CHECK_THROWS_AS(plant->Advance(Hold(Side::kRight), std::nan("")), InputError);
  CHECK_THROWS_AS(plant->AddPush(Push{0.0, 0.1, Vec3(std::nan(""), 0, 0)}), InputError);
  CHECK_THROWS_AS(plant->AddPush(Push{0.0, -0.1, Vec3(1, 0, 0)}), InputError);
  CHECK_THROWS_AS(plant->Reset(Start(Vec2(std::nan(""), 0), Vec2(0, 0)), RandomStream()),
                  InputError);
  ChannelFault f;
  f.channel = "imu.gyro";
  f.type = "bias";
  CHECK_THROWS_AS(plant->AddChannelFault(f), InputError);
}

TEST_CASE("LipmOptions load strictly from YAML and validate") {
  auto load = [](const std::string& text) {
    LipmOptions o;
    LoadValue(ParseYamlText(text, "lipm.yaml"), o, Range::Any());
    o.Validate("lipm.yaml");
    return o;
  };
  const LipmOptions o = load("integrator: closed_form\nrtol: 1.0e-9\nmax_order: 3\n");
  CHECK(o.integrator == "closed_form");
  CHECK(o.rtol == 1e-9);
  CHECK(o.max_order == 3);
  CHECK(o.atol == LipmOptions{}.atol);  // absent keys keep their defaults
  CHECK_THROWS_WITH(load("integrator: rk4\n"), Catch::Contains("integrator"));
  CHECK_THROWS_WITH(load("rtoll: 1e-8\n"), Catch::Contains("rtoll"));
  CHECK_THROWS_WITH(load("rtol: -1\n"), Catch::Contains("rtol"));
  CHECK_THROWS_WITH(load("cvode_method: bdf\nmax_order: 12\n"), Catch::Contains("max_order"));
  LipmOptions bad;
  bad.divergence_guard_m = 0.0;
  CHECK_THROWS_AS(MakeLipmPlant(RobotSpec{}, bad), InputError);
  const nlohmann::json j = ToJson(LipmOptions{});
  CHECK(j.at("integrator") == "arkode_erk");  // the default
  CHECK(j.contains("divergence_guard_m"));
}

TEST_CASE("CVODE and ARKODE match the closed form per 8 ms tick while walking, exchanges included") {
  // The oracle for each tick is a closed-form plant reset to the integrated plant's feedback (in
  // {A}, so frame-free) and given the same command; Feedback is compared in the current {A}.
  const RobotSpec spec = Spec();
  const double w = Omega(spec);
  const std::string integrator = GENERATE(as<std::string>{}, "cvode", "arkode_erk");
  auto cv = MakeLipmPlant(spec, Options(integrator));
  auto cf = MakeLipmPlant(spec, Options("closed_form"));
  ControllerOptions co;
  co.kind = "open_loop";  // the paper's Section 2 walk: realistic leans and exchange timing
  auto controller = MakeController(co, spec);
  const VelocityCommand v{0.0625, 0.0, 0.0};
  SteppingLaw law{w};
  const bool paper_gait = GENERATE(true, false);
  INFO((paper_gait ? "open-loop paper gait" : "test stepping law") << ", " << integrator);
  cv->Reset(paper_gait ? controller->NominalStart(v) : Start(Vec2(0.0, 0.01), Vec2(0.05, 0.0)),
            RandomStream());
  controller->Reset(cv->GetFeedback(), v);
  double worst_m = 0.0, worst_mps = 0.0;
  int exchanges_inside = 0;
  for (int k = 0; k < 1250; ++k) {  // 10 s
    const Feedback fb = cv->GetFeedback();
    const StepCommand c = paper_gait ? controller->Update(fb, v) : law.Update(fb);
    if (c.time_to_touchdown_s > 0.0 && c.time_to_touchdown_s < kDt) ++exchanges_inside;
    cf->Reset(Start(fb.com_A, fb.com_vel_A, fb.support), RandomStream());
    cv->Advance(c, kDt);
    cf->Advance(c, kDt);
    const Feedback a = cv->GetFeedback(), b = cf->GetFeedback();
    REQUIRE(a.support == b.support);
    worst_m = std::max(worst_m, MaxDiff(a.com_A, b.com_A));
    worst_mps = std::max(worst_mps, MaxDiff(a.com_vel_A, b.com_vel_A));
    REQUIRE(cv->GetTruth().tilt_rad < 0.5);  // still walking: the guard never trips here
  }
  INFO("worst per-tick error " << worst_m << " m, " << worst_mps << " m/s; " << exchanges_inside
                               << " exchanges inside a tick");
  CHECK(cv->GetTruth().step_count >= 12);
  CHECK(worst_m < kSegmentTolM);
  CHECK(worst_mps < kSegmentTolMps);
}
