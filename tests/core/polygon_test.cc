// Support polygons and signed distances: docs/monitors.md §1.1 and every row of the §1.2 table.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/polygon.h"

using namespace gaitproof;

namespace {
const FootSpec kFoot{};  // GTX-III sole: x ∈ [−0.08, 0.06], y ∈ [−0.04, 0.04] about the ankle

ConvexPolygon SingleSupport(const Pose2& pose) {
  return SupportPolygon(kFoot, {pose, Pose2{}}, {true, false});
}
}  // namespace

TEST_CASE("Sole corners are the GTX-III rectangle, CCW, rotated and translated") {
  const auto c = SoleCorners(kFoot, Pose2{});
  CHECK(c[0].x() == Approx(-0.08).margin(1e-12));
  CHECK(c[0].y() == Approx(-0.04).margin(1e-12));
  CHECK(c[1].x() == Approx(0.06).margin(1e-12));
  CHECK(c[2].y() == Approx(0.04).margin(1e-12));
  CHECK(c[3].x() == Approx(-0.08).margin(1e-12));
  const Pose2 pose{Vec2(0.1, -0.05), 0.3};
  const auto r = SoleCorners(kFoot, pose);
  const Vec2 expected = Vec2(0.1, -0.05) + Vec2(std::cos(0.3) * 0.06 - std::sin(0.3) * 0.04,
                                                std::sin(0.3) * 0.06 + std::cos(0.3) * 0.04);
  CHECK((r[2] - expected).norm() < 1e-12);
}

TEST_CASE("Signed distance, single support, ankle at origin (docs/monitors.md §1.2 table)") {
  const ConvexPolygon P = SingleSupport(Pose2{});
  REQUIRE(P.n == 4);
  CHECK(SignedDistance(P, Vec2(0.0, 0.0)) == Approx(0.040000000).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.05, 0.0)) == Approx(0.010000000).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.07, 0.0)) == Approx(-0.010000000).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.07, 0.05)) == Approx(-0.014142136).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(-0.09, -0.05)) == Approx(-0.014142136).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.0, 0.039)) == Approx(0.001000000).margin(1e-9));
}

TEST_CASE("Signed distance, single support, rotated foot (docs/monitors.md §1.2 table)") {
  const ConvexPolygon P = SingleSupport(Pose2{Vec2(0.10, -0.05), 0.3});
  REQUIRE(P.n == 4);
  CHECK(SignedDistance(P, Vec2(0.10, -0.05)) == Approx(0.040000000).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.15, -0.02)) == Approx(0.003367569).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.17, -0.05)) == Approx(-0.006873554).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.10, 0.0)) == Approx(-0.007766824).margin(1e-9));
}

TEST_CASE("Double-support hull and its signed distances (docs/monitors.md §1.2 table)") {
  const Pose2 right{Vec2(0.0, -0.05), 0.0}, left{Vec2(0.05, 0.05), 0.0};
  const ConvexPolygon P = SupportPolygon(kFoot, {right, left}, {true, true});
  REQUIRE(P.n == 6);
  // CCW from the lexicographically smallest vertex.
  const double expected[6][2] = {{-0.08, -0.09}, {0.06, -0.09}, {0.11, 0.01},
                                 {0.11, 0.09},   {-0.03, 0.09}, {-0.08, -0.01}};
  for (int i = 0; i < 6; ++i) {
    INFO("vertex " << i);
    CHECK(P.v[i].x() == Approx(expected[i][0]).margin(1e-12));
    CHECK(P.v[i].y() == Approx(expected[i][1]).margin(1e-12));
  }
  CHECK(SignedDistance(P, Vec2(0.02, 0.0)) == Approx(0.076026311).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.025, 0.0)) == Approx(0.071554175).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.12, 0.0)) == Approx(-0.013416408).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(0.10, -0.07)) == Approx(-0.026832816).margin(1e-9));
  CHECK(SignedDistance(P, Vec2(-0.07, 0.08)) == Approx(-0.031304952).margin(1e-9));
}

TEST_CASE("Outside a vertex the distance is Euclidean, not the box-like max of edge offsets") {
  const ConvexPolygon P = SingleSupport(Pose2{});
  // The shortcut −max_i s_i would give −0.01 here; the exact value is −√2·0.01.
  CHECK(SignedDistance(P, Vec2(0.07, 0.05)) < -0.0141);
}

TEST_CASE("Convex hull drops duplicate and collinear points and is CCW") {
  const Vec2 pts[8] = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(2, 1),
                       Vec2(2, 2), Vec2(0, 2), Vec2(0, 0), Vec2(1, 1)};
  const ConvexPolygon h = ConvexHull(pts, 8);
  REQUIRE(h.n == 4);
  CHECK(h.v[0] == Vec2(0, 0));
  CHECK(h.v[1] == Vec2(2, 0));
  CHECK(h.v[2] == Vec2(2, 2));
  CHECK(h.v[3] == Vec2(0, 2));
  double area2 = 0.0;
  for (int i = 0; i < h.n; ++i) {
    const Vec2& a = h.v[i];
    const Vec2& b = h.v[(i + 1) % h.n];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  CHECK(area2 == Approx(8.0));  // positive: counter-clockwise
}

TEST_CASE("Degenerate polygons: points and segments are never inside, none is undefined") {
  const Vec2 same[3] = {Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)};
  const ConvexPolygon point = ConvexHull(same, 3);
  REQUIRE(point.n == 1);
  CHECK(SignedDistance(point, Vec2(1, 1)) == Approx(0.0).margin(1e-15));
  CHECK(SignedDistance(point, Vec2(4, 5)) == Approx(-5.0));

  const Vec2 line[4] = {Vec2(0, 0), Vec2(2, 0), Vec2(1, 0), Vec2(2, 0)};
  const ConvexPolygon seg = ConvexHull(line, 4);
  REQUIRE(seg.n == 2);
  CHECK(SignedDistance(seg, Vec2(1, 0.5)) == Approx(-0.5));
  CHECK(SignedDistance(seg, Vec2(3, 0)) == Approx(-1.0));
  CHECK(SignedDistance(seg, Vec2(1, 0)) == Approx(0.0).margin(1e-15));

  const ConvexPolygon none = SupportPolygon(kFoot, {Pose2{}, Pose2{}}, {false, false});
  CHECK(none.n == 0);
  CHECK(std::isnan(SignedDistance(none, Vec2(0, 0))));
}

TEST_CASE("NaN inputs give NaN, never a pass") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ConvexPolygon P = SingleSupport(Pose2{});
  CHECK(std::isnan(SignedDistance(P, Vec2(nan, 0.0))));
  CHECK(std::isnan(SignedDistance(P, Vec2(0.0, std::numeric_limits<double>::infinity()))));
  const ConvexPolygon bad = SingleSupport(Pose2{Vec2(nan, 0.0), 0.0});
  CHECK(bad.n == 0);
  CHECK(std::isnan(SignedDistance(bad, Vec2(0.0, 0.0))));
  // A NaN foot in double support must not silently shrink the polygon to the other foot.
  const ConvexPolygon ds = SupportPolygon(kFoot, {Pose2{}, Pose2{Vec2(0.0, nan), 0.0}}, {true, true});
  CHECK(ds.n == 0);
}
