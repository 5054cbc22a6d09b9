#pragma once
/// Support polygons and signed distances in the ground plane (monitors.md §1.1, §1.2).
/// Allocation-free: at most 8 vertices (two feet × four sole corners).
#include <array>

#include "core/robot_spec.h"
#include "core/types.h"

namespace gaitproof {

/// A convex polygon, vertices counter-clockwise, no duplicates or collinear points.
struct ConvexPolygon {
  std::array<Vec2, 8> v{};
  int n{0};
};

/// The four sole corners of a foot at `pose`, CCW, in {W}.
std::array<Vec2, 4> SoleCorners(const FootSpec& foot, const Pose2& pose);

/// Convex hull (Andrew's monotone chain) of up to 8 points; drops collinear/duplicate points.
ConvexPolygon ConvexHull(const Vec2* points, int count);

/// Support polygon from the feet in contact: one sole, or the hull of both. n = 0 if none.
ConvexPolygon SupportPolygon(const FootSpec& foot, const std::array<Pose2, 2>& poses,
                             const std::array<bool, 2>& in_contact);

/// Signed Euclidean distance from p to the polygon boundary: positive inside, negative outside.
/// n = 1 / n = 2 give the negated point / segment distance. NaN if n = 0 or p is not finite.
double SignedDistance(const ConvexPolygon& poly, const Vec2& p);

}  // namespace gaitproof
