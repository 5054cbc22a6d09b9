#pragma once
/// Units and frames.
///
/// SI units everywhere (m, s, kg, N, rad); names carry the unit where it is not obvious
/// (`impulse_Ns`, `latency_s`). Frames follow the paper: {W} world (z up, x forward at start,
/// y left), {A} the support-ankle frame (origin at the support ankle projected to the ground,
/// x along the foot, y left, z up), {B} the COM plane frame at height z0 parallel to {A}.
/// A suffix names the frame: `com_W`, `zmp_A`.
#include <Eigen/Core>
#include <cmath>

namespace gaitproof {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Support side λ of the paper. λ = +1 when the RIGHT foot supports (the COM and the swing
/// foot are then at +y of the support ankle), λ = −1 when the LEFT foot supports.
enum class Side : int { kRight = +1, kLeft = -1 };

/// λ as a number (+1 right support, −1 left support).
inline double Lambda(Side s) { return static_cast<double>(static_cast<int>(s)); }
inline Side Other(Side s) { return s == Side::kRight ? Side::kLeft : Side::kRight; }
/// Index into per-foot arrays: 0 = right foot, 1 = left foot.
inline int FootIndex(Side s) { return s == Side::kRight ? 0 : 1; }
inline const char* SideName(Side s) { return s == Side::kRight ? "right" : "left"; }

/// Planar rotation R(ψ) = [[cos ψ, −sin ψ], [sin ψ, cos ψ]].
inline Vec2 Rotate(double psi_rad, const Vec2& v) {
  const double c = std::cos(psi_rad), s = std::sin(psi_rad);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

/// Planar pose of a foot: ankle ground projection and yaw, in {W}.
struct Pose2 {
  Vec2 p_W{0.0, 0.0};
  double yaw_rad{0.0};

  /// A point given in this pose's frame, expressed in {W}.
  Vec2 ToWorld(const Vec2& p_local) const { return p_W + Rotate(yaw_rad, p_local); }
  /// A point given in {W}, expressed in this pose's frame.
  Vec2 ToLocal(const Vec2& p_world) const { return Rotate(-yaw_rad, p_world - p_W); }
  /// A direction (velocity) given in {W}, expressed in this pose's frame.
  Vec2 DirToLocal(const Vec2& v_world) const { return Rotate(-yaw_rad, v_world); }
  Vec2 DirToWorld(const Vec2& v_local) const { return Rotate(yaw_rad, v_local); }
};

inline bool AllFinite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
inline bool AllFinite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace gaitproof
