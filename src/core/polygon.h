#pragma once
/// Support polygons and signed distances in the ground plane (docs/monitors.md §1.1, §1.2).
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

/// Convex hull (Andrew's monotone chain, §1.1) of 0..8 points; drops collinear and duplicate
/// points (pops on cross ≤ 0). Vertices are CCW starting at the lexicographically smallest
/// (x, then y) point; n = 1 for coincident points, n = 2 for collinear ones. Any non-finite
/// point gives n = 0 (undefined), never a silently smaller polygon. count > 8 throws
/// RuntimeFailure (a programming error: two feet have 8 corners).
ConvexPolygon ConvexHull(const Vec2* points, int count);

/// Support polygon from the true foot poses of the feet in contact (§1.1): the hull of the
/// sole corners of one foot or both. n = 0 if no foot is in contact or a pose is not finite.
/// poses/in_contact are indexed [0] right, [1] left.
ConvexPolygon SupportPolygon(const FootSpec& foot, const std::array<Pose2, 2>& poses,
                             const std::array<bool, 2>& in_contact);

/// Signed Euclidean distance from p to the polygon boundary (§1.2), metres: positive inside,
/// negative outside, exact on both sides (inside: −max_i n_i·(p − V_i); outside: minus the
/// distance to the nearest edge segment). Edges shorter than 1e-12 m are skipped when
/// normalising. n = 1 / n = 2 give the negated point / segment distance (never inside).
/// NaN if n = 0, or p or a vertex is not finite.
double SignedDistance(const ConvexPolygon& poly, const Vec2& p);

}  // namespace gaitproof
