// Capture regions: docs/monitors.md §2.1 (both d_N tables), §2.2 (time-aware table), §2.3 (box
// interval table) and the §2.3 nominal-gait margin trace.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/robot_spec.h"
#include "monitors/capture_region.h"

using namespace gaitproof;

namespace {
const double kOmega0 = std::sqrt(9.81 / 0.256);
constexpr double kL = 0.12;
constexpr double kDts = 0.4;

double D(int n, double r, double dt_first, double dt_s = kDts) {
  return IsotropicCaptureRadius(n, r, kL, dt_first, dt_s, kOmega0);
}
}  // namespace

TEST_CASE("Isotropic d_N, fixed delay, GTX-III (docs/monitors.md §2.1 first table)") {
  struct Row {
    double r, d0, d1, d2, d3, dinf;
  };
  const Row rows[] = {{0.0, 0.0, 0.010088, 0.010936, 0.011007, 0.011014},
                      {0.015, 0.015, 0.025088, 0.025936, 0.026007, 0.026014},
                      {0.030, 0.030, 0.040088, 0.040936, 0.041007, 0.041014},
                      {0.040, 0.040, 0.050088, 0.050936, 0.051007, 0.051014}};
  for (const Row& w : rows) {
    INFO("r_max = " << w.r);
    CHECK(D(0, w.r, kDts) == Approx(w.d0).margin(1e-6));
    CHECK(D(1, w.r, kDts) == Approx(w.d1).margin(1e-6));
    CHECK(D(2, w.r, kDts) == Approx(w.d2).margin(1e-6));
    CHECK(D(3, w.r, kDts) == Approx(w.d3).margin(1e-6));
    CHECK(D(kInfiniteSteps, w.r, kDts) == Approx(w.dinf).margin(1e-6));
  }
  // b and b/(1 − b) as printed.
  const double b = std::exp(-kOmega0 * kDts);
  CHECK(b == Approx(0.0840674).margin(1e-7));
  CHECK(b / (1 - b) == Approx(0.0917834).margin(1e-7));
}

TEST_CASE("Isotropic d_N sensitivity to the step time (docs/monitors.md §2.1 second table)") {
  const double rows[][4] = {{0.1, 0.079616, 0.114409, 0.155002},
                            {0.2, 0.049793, 0.059881, 0.064001},
                            {0.3, 0.033735, 0.036660, 0.037201},
                            {0.4, 0.025088, 0.025936, 0.026014}};
  for (const auto& w : rows) {
    INFO("dt_s = " << w[0]);
    CHECK(D(1, 0.015, w[0], w[0]) == Approx(w[1]).margin(1e-6));
    CHECK(D(2, 0.015, w[0], w[0]) == Approx(w[2]).margin(1e-6));
    CHECK(D(kInfiniteSteps, 0.015, w[0], w[0]) == Approx(w[3]).margin(1e-6));
  }
}

TEST_CASE("Time-aware isotropic d_N(dt_1) (docs/monitors.md §2.2 table)") {
  const double rows[][4] = {{0.0, 0.135000, 0.145088, 0.146014},
                            {0.1, 0.079616, 0.085048, 0.085546},
                            {0.2, 0.049793, 0.052718, 0.052987},
                            {0.3, 0.033735, 0.035310, 0.035454}};
  for (const auto& w : rows) {
    INFO("dt_1 = " << w[0]);
    CHECK(D(1, 0.015, w[0]) == Approx(w[1]).margin(1e-6));
    CHECK(D(2, 0.015, w[0]) == Approx(w[2]).margin(1e-6));
    CHECK(D(kInfiniteSteps, 0.015, w[0]) == Approx(w[3]).margin(1e-6));
  }
  // dt_1 = dt_s reduces to the fixed-delay radius; a large N approaches the closed form.
  CHECK(D(2, 0.015, kDts) == Approx(0.025936).margin(1e-6));
  CHECK(D(30, 0.015, 0.1) == Approx(D(kInfiniteSteps, 0.015, 0.1)).margin(1e-12));
}

TEST_CASE("Box capture intervals, GTX-III, right stance (docs/monitors.md §2.3 table)") {
  const BoxCaptureLimits lim = BoxCaptureLimits::FromSpec(RobotSpec{});
  CHECK(lim.min_step_time_s == 0.4);
  CHECK(lim.CopInscribedRadius() == Approx(0.015));
  struct Row {
    int n;
    double x04, ylo04, yhi04, x0, ylo0, yhi0;
  };
  const Row rows[] = {{0, 0.030000, -0.015, 0.015, 0.030, -0.015, 0.015},
                      {1, 0.040088, -0.015, 0.028451, 0.150000, -0.015, 0.175000},
                      {2, 0.040936, -0.015, 0.028451, 0.160088, -0.015, 0.175000},
                      {8, 0.041014, -0.015, 0.028451, 0.161014, -0.015, 0.175000}};
  for (const Row& w : rows) {
    INFO("N = " << w.n);
    const CaptureBox a = BoxCaptureRegion(lim, Side::kRight, w.n, 0.4, kOmega0);
    CHECK(a.x_m.lo == Approx(-w.x04).margin(1e-6));
    CHECK(a.x_m.hi == Approx(w.x04).margin(1e-6));
    CHECK(a.y_m.lo == Approx(w.ylo04).margin(1e-6));
    CHECK(a.y_m.hi == Approx(w.yhi04).margin(1e-6));
    const CaptureBox b = BoxCaptureRegion(lim, Side::kRight, w.n, 0.0, kOmega0);
    CHECK(b.x_m.lo == Approx(-w.x0).margin(1e-6));
    CHECK(b.x_m.hi == Approx(w.x0).margin(1e-6));
    CHECK(b.y_m.lo == Approx(w.ylo0).margin(1e-6));
    CHECK(b.y_m.hi == Approx(w.yhi0).margin(1e-6));
    // Left stance is the mirror image laterally.
    const CaptureBox m = BoxCaptureRegion(lim, Side::kLeft, w.n, 0.4, kOmega0);
    CHECK(m.y_m.lo == Approx(-w.yhi04).margin(1e-6));
    CHECK(m.y_m.hi == Approx(-w.ylo04).margin(1e-6));
    CHECK(m.x_m.hi == Approx(w.x04).margin(1e-6));
  }
}

TEST_CASE("Box signed distance: exact inside, Euclidean outside") {
  const CaptureBox box{{-1.0, 2.0}, {-0.5, 0.5}};
  CHECK(BoxSignedDistance(box, Vec2(0.0, 0.0)) == Approx(0.5));
  CHECK(BoxSignedDistance(box, Vec2(1.8, 0.0)) == Approx(0.2));
  CHECK(BoxSignedDistance(box, Vec2(3.0, 0.0)) == Approx(-1.0));
  CHECK(BoxSignedDistance(box, Vec2(5.0, 4.5)) == Approx(-5.0));  // 3-4-5 from the corner
  CHECK(BoxSignedDistance(box, Vec2(2.0, 0.5)) == Approx(0.0).margin(1e-15));
  CHECK(std::isnan(BoxSignedDistance(box, Vec2(std::nan(""), 0.0))));
}

TEST_CASE("First-step delay is the time to the earliest touchdown") {
  CHECK(FirstStepDelay(0.4, 0.0) == Approx(0.4));
  CHECK(FirstStepDelay(0.4, 0.25) == Approx(0.15));
  CHECK(FirstStepDelay(0.4, 0.7) == 0.0);
}

TEST_CASE("Box lateral recursion alternates the stance side (asymmetric CoP limits)") {
  // CoP λZ_y ∈ [−0.01, 0.02], steps λL_y ∈ [0, 0.16], T = 0.4, E = e^{ω0 T}. By hand, in
  // mirrored coordinates, with the next stance's region seen as [−J.hi, −J.lo]:
  //   J_1 = [−0.01 − 0.01/E, 0.02 + 0.15/E] = [−0.0108407, 0.0326101]
  //   J_2 = [−0.01 + (−J_1.hi + 0.01)/E, 0.02 + (−J_1.lo + 0.14)/E] = [−0.0119008, 0.0326808]
  //   I_3(Δt_1 = 0) = hull(CoP, [−J_2.hi, −J_2.lo + 0.16]) = [−0.0326808, 0.1719008]
  BoxCaptureLimits lim;
  lim.cop_y_m = {-0.01, 0.02};
  lim.step_y_m = {0.0, 0.16};
  const CaptureBox now = BoxCaptureRegion(lim, Side::kRight, 3, 0.0, kOmega0);
  CHECK(now.y_m.lo == Approx(-0.0326808).margin(1e-6));
  CHECK(now.y_m.hi == Approx(0.1719008).margin(1e-6));
  const CaptureBox later = BoxCaptureRegion(lim, Side::kRight, 3, 0.4, kOmega0);
  CHECK(later.y_m.lo == Approx(-0.0119067).margin(1e-6));
  CHECK(later.y_m.hi == Approx(0.0327699).margin(1e-6));
  const CaptureBox left = BoxCaptureRegion(lim, Side::kLeft, 3, 0.0, kOmega0);
  CHECK(left.y_m.lo == Approx(-0.1719008).margin(1e-6));
  CHECK(left.y_m.hi == Approx(0.0326808).margin(1e-6));
}
