#include "core/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace gaitproof {
namespace {

/// Edges shorter than this are skipped when normalising (docs/monitors.md §1.2).
constexpr double kMinEdgeLength_m = 1e-12;

/// z of (a − o) × (b − o): > 0 for a left (counter-clockwise) turn o → a → b.
double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Euclidean distance from p to the closed segment [a, b].
double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= kMinEdgeLength_m * kMinEdgeLength_m) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - a - t * ab).norm();
}

}  // namespace

std::array<Vec2, 4> SoleCorners(const FootSpec& foot, const Pose2& pose) {
  return {pose.ToWorld(Vec2(foot.x_back(), foot.y_right())),
          pose.ToWorld(Vec2(foot.x_front(), foot.y_right())),
          pose.ToWorld(Vec2(foot.x_front(), foot.y_left())),
          pose.ToWorld(Vec2(foot.x_back(), foot.y_left()))};
}

ConvexPolygon ConvexHull(const Vec2* points, int count) {
  constexpr int kMax = static_cast<int>(std::tuple_size<decltype(ConvexPolygon::v)>::value);
  GP_CHECK(count >= 0 && count <= kMax, "ConvexHull takes 0.." << kMax << " points, got " << count);
  ConvexPolygon hull;
  std::array<Vec2, kMax> sorted;
  for (int i = 0; i < count; ++i) {
    // A non-finite point makes the polygon undefined rather than silently smaller.
    if (!AllFinite(points[i])) return hull;
    sorted[i] = points[i];
  }
  auto less = [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  // Insertion sort by (x, y) with exact duplicates dropped: at most 8 points, no allocation.
  int m = 0;
  for (int i = 0; i < count; ++i) {
    const Vec2 p = sorted[i];
    int j = m;
    while (j > 0 && less(p, sorted[j - 1])) --j;
    if (j > 0 && sorted[j - 1] == p) continue;
    for (int k = m; k > j; --k) sorted[k] = sorted[k - 1];
    sorted[j] = p;
    ++m;
  }
  if (m <= 2) {
    for (int i = 0; i < m; ++i) hull.v[i] = sorted[i];
    hull.n = m;
    return hull;
  }
  // Andrew's monotone chain: lower chain left to right, then upper chain right to left.
  // Popping on cross <= 0 drops collinear points. At most m + 1 entries before the last pop.
  std::array<Vec2, 2 * kMax> chain;
  int k = 0;
  for (int i = 0; i < m; ++i) {
    while (k >= 2 && Cross(chain[k - 2], chain[k - 1], sorted[i]) <= 0.0) --k;
    chain[k++] = sorted[i];
  }
  const int lower_size = k + 1;
  for (int i = m - 2; i >= 0; --i) {
    while (k >= lower_size && Cross(chain[k - 2], chain[k - 1], sorted[i]) <= 0.0) --k;
    chain[k++] = sorted[i];
  }
  hull.n = k - 1;  // the last point repeats the first
  for (int i = 0; i < hull.n; ++i) hull.v[i] = chain[i];
  return hull;
}

ConvexPolygon SupportPolygon(const FootSpec& foot, const std::array<Pose2, 2>& poses,
                             const std::array<bool, 2>& in_contact) {
  std::array<Vec2, 8> corners;
  int count = 0;
  for (int f = 0; f < 2; ++f) {
    if (!in_contact[f]) continue;
    const std::array<Vec2, 4> sole = SoleCorners(foot, poses[f]);
    for (const Vec2& c : sole) corners[count++] = c;
  }
  return ConvexHull(corners.data(), count);
}

double SignedDistance(const ConvexPolygon& poly, const Vec2& p) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (poly.n <= 0 || !AllFinite(p)) return nan;
  for (int i = 0; i < poly.n; ++i)
    if (!AllFinite(poly.v[i])) return nan;
  if (poly.n == 1) return -(p - poly.v[0]).norm();
  if (poly.n == 2) return -SegmentDistance(p, poly.v[0], poly.v[1]);

  double max_s = -std::numeric_limits<double>::infinity();
  double min_seg = std::numeric_limits<double>::infinity();
  bool any_edge = false;
  for (int i = 0; i < poly.n; ++i) {
    const Vec2& a = poly.v[i];
    const Vec2& b = poly.v[(i + 1) % poly.n];
    min_seg = std::min(min_seg, SegmentDistance(p, a, b));
    const Vec2 e = b - a;
    const double len = e.norm();
    if (len < kMinEdgeLength_m) continue;
    any_edge = true;
    const Vec2 n_out(e.y() / len, -e.x() / len);
    max_s = std::max(max_s, n_out.dot(p - a));
  }
  // A polygon whose edges are all shorter than the threshold is a point: never "inside".
  if (any_edge && max_s <= 0.0) return -max_s;
  return -min_seg;
}

}  // namespace gaitproof
