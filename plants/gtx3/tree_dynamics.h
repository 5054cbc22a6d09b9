#pragma once
/// Rigid-body dynamics of a floating kinematic tree (a free base and one revolute joint per
/// further body), for the semi-implicit stepper's hot loop (multibody.h). Simbody builds the
/// same tree and remains its oracle: poses, velocities, the mass matrix, the point Jacobians,
/// the generalized forces and N(q) are tested equal to Simbody's to round-off
/// (tests/plants/gtx3/integrator_test.cc). Every method after construction runs without heap
/// allocation: sizes are bounded at compile time (kMaxTreeBodies).
///
/// Generalized coordinates, in Simbody's order for a Free base followed by Pins in body order:
///   q = [base orientation quaternion (w, x, y, z), base origin in {W}, joint angles],
///   u = [base angular velocity in {W}, base origin velocity in {W}, joint rates].
/// Body i ≥ 1 owns coordinate q[6 + i] and speed u[5 + i].
///
/// Algorithms: forward kinematics and velocities parent to child; the generalized forces
/// Jᵀ·F_applied − c(q, u) by the recursive Newton–Euler algorithm at u̇ = 0 (moments about
/// each body origin); the mass matrix by composite rigid bodies (each subtree's mass, COM and
/// inertia about its COM). All vectors are in {W}.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gaitproof::gtx3 {

constexpr int kMaxTreeBodies = 24;
constexpr int kMaxTreeU = 6 + kMaxTreeBodies - 1;
constexpr int kMaxTreeQ = kMaxTreeU + 1;

using TreeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTreeQ, 1>;
using TreeMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTreeU, kMaxTreeU>;
/// A point's linear-velocity Jacobian over its body's chain of mobilities (ChainColumns).
using ChainJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxTreeU>;

/// One body as given to the model builder: body frame at q = 0 in its parent's frame, the
/// revolute axis in its own frame (unit), mass properties about its COM in its own frame.
struct TreeBody {
  int parent{-1};   ///< −1 for the base (body 0 only)
  Eigen::Isometry3d X_PB{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis_B{Eigen::Vector3d::UnitZ()};
  double mass{0.0};
  Eigen::Vector3d com_B{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d inertia_com_B{Eigen::Matrix3d::Zero()};
};

class TreeDynamics {
 public:
  /// Bodies in parent-before-child order, body 0 the free base. Throws std::invalid_argument
  /// on another order, too many bodies, or a non-positive total mass.
  explicit TreeDynamics(const std::vector<TreeBody>& bodies);

  int num_bodies() const { return n_; }
  int nq() const { return 7 + (n_ - 1); }
  int nu() const { return 6 + (n_ - 1); }
  double total_mass() const { return total_mass_; }

  /// Sets q and u and computes every body's pose, velocity and velocity-product acceleration.
  void SetState(const TreeVector& q, const TreeVector& u);
  const TreeVector& q() const { return q_; }
  const TreeVector& u() const { return u_; }

  const Eigen::Matrix3d& R(int i) const { return body_[i].R; }        ///< body frame orientation in {W}
  const Eigen::Vector3d& origin(int i) const { return body_[i].o; }   ///< body frame origin in {W}
  const Eigen::Vector3d& omega(int i) const { return body_[i].w; }    ///< angular velocity
  /// Velocity of body i's material point now at p (in {W}).
  Eigen::Vector3d PointVelocity(int i, const Eigen::Vector3d& p) const {
    return body_[i].v + body_[i].w.cross(p - body_[i].o);
  }
  Eigen::Vector3d Com() const;
  Eigen::Vector3d ComVelocity() const;

  /// The mobilities that move body i: the base's six, then one per joint from the root down.
  int chain_size(int i) const { return chain_size_[i]; }
  int chain_column(int i, int k) const { return chain_[i][k]; }
  /// Linear-velocity Jacobian of body i's point now at p, over its chain columns.
  void PointJacobian(int i, const Eigen::Vector3d& p, ChainJacobian* J) const;

  /// Mass matrix (nu × nu) at the current state.
  void MassMatrix(TreeMatrix* M) const;

  /// Applied loads, accumulated until ClearLoads(): a force at a point of a body, and
  /// generalized (mobility) forces.
  void ClearLoads();
  void AddForce(int body, const Eigen::Vector3d& point_W, const Eigen::Vector3d& force_W);
  void AddGeneralizedForce(int u_index, double f) { tau_[u_index] += f; }
  /// Gravity g (m/s², along −z) on every body from its COM.
  void AddGravity(double g);

  /// f − c(q, u): the applied loads as generalized forces minus the velocity-product terms
  /// (what Simbody's calcResidualForceIgnoringConstraints gives at u̇ = 0, negated).
  void GeneralizedForces(TreeVector* b) const;

  /// q̇ = N(q)·u for speeds `u` (the base quaternion's rate from its angular velocity).
  void Qdot(const TreeVector& u, TreeVector* qdot) const;

  /// Acceleration of the station p_B (body-frame point) of the base for accelerations u̇.
  Eigen::Vector3d BaseStationAcceleration(const Eigen::Vector3d& p_B, const TreeVector& udot) const;

 private:
  struct Const {
    int parent{-1};
    Eigen::Matrix3d R_PB;     // X_PB at q = 0
    Eigen::Vector3d p_PB;
    Eigen::Vector3d axis_B;
    double mass{0.0};
    Eigen::Vector3d com_B;
    Eigen::Matrix3d inertia_com_B;
  };
  struct Kin {
    Eigen::Matrix3d R;
    Eigen::Vector3d o, w, v;  // origin, angular velocity, origin velocity
    Eigen::Vector3d axis;     // joint axis in {W}
    Eigen::Vector3d alpha, acc;  // velocity-product angular and origin accelerations (u̇ = 0)
    Eigen::Vector3d com;
    Eigen::Matrix3d I;        // inertia about the COM in {W}
  };
  struct Load {
    Eigen::Vector3d f, m;     // force and moment about the body origin
  };

  int n_{0};
  double total_mass_{0.0};
  std::array<Const, kMaxTreeBodies> const_{};
  std::array<Kin, kMaxTreeBodies> body_{};
  std::array<Load, kMaxTreeBodies> load_{};
  std::array<std::array<int, kMaxTreeU>, kMaxTreeBodies> chain_{};
  std::array<int, kMaxTreeBodies> chain_size_{};
  TreeVector q_, u_, tau_;
};

}  // namespace gaitproof::gtx3
