#include "plants/gtx3/multibody.h"

#include <Simbody.h>

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gaitproof::gtx3 {
namespace {

SimTK::Vec3 ToSim(const V3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
V3 FromSim(const SimTK::Vec3& v) { return V3(v[0], v[1], v[2]); }

SimTK::Transform ToSim(const Iso3& X) {
  const Mat3& R = X.linear();
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Transform(SimTK::Rotation(m, true), ToSim(V3(X.translation())));
}
Iso3 FromSim(const SimTK::Transform& X) {
  Iso3 out = Iso3::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = X.R().asMat33()(i, j);
  out.translation() = FromSim(X.p());
  return out;
}

/// Inertia about the body origin, in the body frame, of mass m at com with I_com.
SimTK::Inertia OriginInertia(double m, const V3& com, const Mat3& I_com) {
  const Mat3 I = I_com + m * (com.squaredNorm() * Mat3::Identity() - com * com.transpose());
  return SimTK::Inertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
}

/// Position servos (docs/plants.md §2.3). Targets are inputs held between restarts.
class ServoForce : public SimTK::Force::Custom::Implementation {
 public:
  ServoForce(std::vector<SimTK::MobilizedBody> joints, const ServoSpec& spec)
      : joints_(std::move(joints)), spec_(spec) {
    target_.setZero();
    scale_.setOnes();
  }
  /// Torque of servo i at joint angle q and rate u, with its own stiffness k = −∂τ/∂q and
  /// damping d = −∂τ/∂u (both ≥ 0; what the semi-implicit integrator treats implicitly).
  double Torque(int i, double q, double u, double* k, double* d) const {
    const double half_backlash = 0.5 * spec_.backlash_rad;
    const double e_raw = target_[i] - q;
    double e = e_raw;
    double de_dq = -1.0;
    if (half_backlash > 0.0) {
      const double th = std::tanh(e_raw / half_backlash);
      e -= half_backlash * th;
      de_dq = -(th * th);  // −(1 − sech²)
    }
    const double tc = std::tanh(u / spec_.coulomb_velocity_radps);
    double tau = spec_.kp_Nm_per_rad * e - spec_.kd_Nms_per_rad * u - spec_.coulomb_friction_Nm * tc;
    double kk = -spec_.kp_Nm_per_rad * de_dq;
    double dd = spec_.kd_Nms_per_rad + spec_.coulomb_friction_Nm / spec_.coulomb_velocity_radps * (1.0 - tc * tc);
    const double sign = tau >= 0.0 ? 1.0 : -1.0;
    const double line = 1.0 - sign * u / spec_.no_load_speed_radps;
    const double tau_max = scale_[i] * spec_.stall_torque_Nm * std::clamp(line, 0.0, 1.0);
    if (std::abs(tau) > tau_max) {
      tau = sign * tau_max;
      kk = 0.0;
      dd = (line > 0.0 && line < 1.0) ? scale_[i] * spec_.stall_torque_Nm / spec_.no_load_speed_radps : 0.0;
    }
    if (k != nullptr) *k = kk;
    if (d != nullptr) *d = dd;
    return tau;
  }

  /// Caches each joint's coordinate and speed index (fixed once the model is realized).
  void SetIndices(const SimTK::State& s) {
    for (int i = 0; i < kNumServos; ++i) {
      q_index_[static_cast<std::size_t>(i)] = joints_[static_cast<std::size_t>(i)].getFirstQIndex(s);
      u_index_[static_cast<std::size_t>(i)] = joints_[static_cast<std::size_t>(i)].getFirstUIndex(s);
    }
  }
  int q_index(int i) const { return q_index_[static_cast<std::size_t>(i)]; }
  int u_index(int i) const { return u_index_[static_cast<std::size_t>(i)]; }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const SimTK::Vector& q = s.getQ();
    const SimTK::Vector& u = s.getU();
    for (int i = 0; i < kNumServos; ++i) mobility_forces[u_index(i)] += Torque(i, q[q_index(i)], u[u_index(i)], nullptr, nullptr);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  JointVector target_;
  JointVector scale_;

 private:
  std::vector<SimTK::MobilizedBody> joints_;
  ServoSpec spec_;
  std::array<int, kNumServos> q_index_{};
  std::array<int, kNumServos> u_index_{};
};

struct SphereDef {
  SimTK::MobilizedBody body;
  int link{-1};   ///< model link index
  SimTK::Vec3 centre_B;
  double radius{0.0};
  double k{0.0};  ///< (4/3)·E·sqrt(R)
  int foot{-1};
};

/// Hertz + Hunt-Crossley normal force with regularised Stribeck friction (Sherman et al.'s
/// smooth form), every sphere against the plane z = 0 of Ground.
class ContactForce : public SimTK::Force::Custom::Implementation {
 public:
  ContactForce(std::vector<SphereDef> spheres, const ContactSpec& spec) : spheres_(std::move(spheres)), spec_(spec) {}

  /// The contact law: ground force on a sphere penetrating `pen` whose material point at the
  /// contact moves with velocity v (ground frame).
  SimTK::Vec3 Law(double k, double pen, const SimTK::Vec3& v) const {
    const double pen_rate = -v[2];
    const double fn = std::max(0.0, k * std::pow(pen, 1.5) * (1.0 + 1.5 * spec_.dissipation_s_per_m * pen_rate));
    SimTK::Vec3 f(0.0, 0.0, fn);
    const double slip = std::hypot(v[0], v[1]);
    if (slip > 0.0 && fn > 0.0) {
      const double x = slip / spec_.transition_velocity_mps;
      const double mus = friction_scale_ * spec_.static_friction;
      const double mud = friction_scale_ * spec_.dynamic_friction;
      const double mu = std::min(x, 1.0) * (mud + 2.0 * (mus - mud) / (1.0 + x * x)) +
                        spec_.viscous_friction_s_per_m * slip;
      f[0] = -mu * fn * v[0] / slip;
      f[1] = -mu * fn * v[1] / slip;
    }
    return f;
  }

  /// Penetration, ground contact point, the velocity of the body's material point there and
  /// the body origin (all in ground). False: the sphere does not touch the ground.
  bool Kinematics(const SimTK::State& s, std::size_t i, double* pen, SimTK::Vec3* point_G, SimTK::Vec3* v_G,
                  SimTK::Vec3* origin_G = nullptr) const {
    const SphereDef& d = spheres_[i];
    const SimTK::Transform& X_GB = d.body.getBodyTransform(s);
    const SimTK::Vec3 c = X_GB * d.centre_B;
    *pen = d.radius - c[2];
    if (*pen <= 0.0) return false;
    *point_G = SimTK::Vec3(c[0], c[1], 0.0);
    const SimTK::SpatialVec& V_GB = d.body.getBodyVelocity(s);
    *v_G = V_GB[1] + V_GB[0] % (*point_G - X_GB.p());
    if (origin_G != nullptr) *origin_G = X_GB.p();
    return true;
  }

  /// Force of the ground on sphere i, and its application point in {W}. False: no contact.
  bool SphereForce(const SimTK::State& s, std::size_t i, SimTK::Vec3* point_G, SimTK::Vec3* force_G) const {
    double pen = 0.0;
    SimTK::Vec3 v(0);
    if (!Kinematics(s, i, &pen, point_G, &v)) return false;
    *force_G = Law(spheres_[i].k, pen, v);
    return true;
  }

  /// The law's derivatives at sphere i's contact: B = −∂f/∂v (3×3) and K = −∂f/∂z (the force
  /// change per unit lift of the sphere, 3×1), by forward differences.
  bool Derivatives(const SimTK::State& s, std::size_t i, SimTK::Vec3* point_G, Eigen::Matrix3d* B,
                   Eigen::Vector3d* K) const {
    double pen = 0.0;
    SimTK::Vec3 v(0);
    if (!Kinematics(s, i, &pen, point_G, &v)) return false;
    const double k = spheres_[i].k;
    const SimTK::Vec3 f0 = Law(k, pen, v);
    const double dv = 1e-3 * spec_.transition_velocity_mps;
    for (int j = 0; j < 3; ++j) {
      SimTK::Vec3 v1 = v;
      v1[j] += dv;
      const SimTK::Vec3 col = -(Law(k, pen, v1) - f0) / dv;
      for (int r = 0; r < 3; ++r) (*B)(r, j) = col[r];
    }
    const double dz = 1e-3 * pen;
    const SimTK::Vec3 dfz = (Law(k, pen + dz, v) - f0) / dz;  // lifting by dz reduces the penetration by dz
    *K = Eigen::Vector3d(dfz[0], dfz[1], dfz[2]);
    return true;
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    double pen = 0.0;
    SimTK::Vec3 p(0), v(0), o(0);
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      if (!Kinematics(s, i, &pen, &p, &v, &o)) continue;
      const SimTK::Vec3 f = Law(spheres_[i].k, pen, v);
      body_forces[spheres_[i].body.getMobilizedBodyIndex()] += SimTK::SpatialVec((p - o) % f, f);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  const std::vector<SphereDef>& spheres() const { return spheres_; }
  double friction_scale_{1.0};

 private:
  std::vector<SphereDef> spheres_;
  ContactSpec spec_;
};

/// Push on the torso COM plus the model-error gravity loads.
class TorsoLoad : public SimTK::Force::Custom::Implementation {
 public:
  TorsoLoad(SimTK::MobilizedBody torso, SimTK::Vec3 com_B, double torso_mass, double g)
      : torso_(torso), com_B_(com_B), torso_mass_(torso_mass), g_(g) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    if (push_W_.norm() > 0.0) torso_.applyForceToBodyPoint(s, com_B_, push_W_, body_forces);
    if (dm_ != 0.0) torso_.applyForceToBodyPoint(s, dm_at_B_, SimTK::Vec3(0, 0, -dm_ * g_), body_forces);
    if (com_shift_B_.norm() > 0.0) {
      const SimTK::Vec3 w(0, 0, -torso_mass_ * g_);
      torso_.applyForceToBodyPoint(s, com_B_ + com_shift_B_, w, body_forces);
      torso_.applyForceToBodyPoint(s, com_B_, -w, body_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  SimTK::Vec3 push_W_{0, 0, 0};
  double dm_{0.0};
  SimTK::Vec3 dm_at_B_{0, 0, 0};
  SimTK::Vec3 com_shift_B_{0, 0, 0};

 private:
  SimTK::MobilizedBody torso_;
  SimTK::Vec3 com_B_;
  double torso_mass_;
  double g_;
};

}  // namespace

struct Multibody::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody> link_mobods;       // model link order
  std::vector<SimTK::MobilizedBody> servo_mobods;      // servo order
  std::vector<SimTK::MobilizedBody> rotor_mobods;      // servo order (geared_rotor only)
  SimTK::MobilizedBody::Free base;
  ServoForce* servo{nullptr};
  ContactForce* contact{nullptr};
  TorsoLoad* load{nullptr};
  SimTK::State state;
  std::unique_ptr<SimTK::Integrator> integ;  // null: the semi-implicit stepper below
  SimTK::Vec3 imu_station_B{0, 0, 0};
  SimTK::Rotation R_B_imu;
  double gear_ratio{1.0};
  double total_mass{0.0};
  bool has_rotors{false};
  double gravity_mps2{0.0};

  // Semi-implicit stepper (integrator.method semi_implicit).
  double step_s{0.0};
  double joint_armature{0.0};          // added to each servo joint's diagonal of M
  struct BodyRange {
    SimTK::MobilizedBody body;
    int q0, nq, u0, nu;
  };
  std::vector<BodyRange> ranges;       // each mobilized body's slice of q and u
  int base_q{0};
  SimTK::Matrix M;
  SimTK::Vector residual, udot, qdot, q_next, u_next;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;   // friction makes the matrix unsymmetric
  SimTK::Matrix JS;

  // The stepper's own joint-space view of the same tree (bodies, frames, mass properties as
  // given to Simbody): the mass matrix as Σ_b J_bᵀ·diag(I_b, m_b)·J_b over the bodies' COM
  // Jacobians and the contact-point Jacobians, each over the bodies' own chains of mobilities.
  // Tested against Simbody's calcM and calcStationJacobian.
  struct TreeLink {
    double mass{0.0};
    Eigen::Vector3d com_B{Eigen::Vector3d::Zero()};
    Eigen::Matrix3d inertia_com_B{Eigen::Matrix3d::Zero()};
    Eigen::Vector3d axis_B{Eigen::Vector3d::UnitZ()};
    std::vector<int> pins;   // the pin links from the root down to this link (itself included)
    std::vector<int> cols;   // their mobilities: the base's six, then one per pin
  };
  std::vector<TreeLink> tree;
  std::vector<Eigen::Matrix3d> R_G;   // per link, at the current state
  std::vector<Eigen::Vector3d> o_G, a_G;
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jp, Jw;
  Eigen::MatrixXd block;

  void TreeFrames(const SimTK::State& s) {
    const std::size_t nl = tree.size();
    R_G.resize(nl);
    o_G.resize(nl);
    a_G.resize(nl);
    for (std::size_t i = 0; i < nl; ++i) {
      const SimTK::Transform& X = link_mobods[i].getBodyTransform(s);
      for (int r = 0; r < 3; ++r) {
        o_G[i][r] = X.p()[r];
        for (int c = 0; c < 3; ++c) R_G[i](r, c) = X.R().asMat33()(r, c);
      }
      a_G[i] = R_G[i] * tree[i].axis_B;
    }
  }

  /// Linear-velocity Jacobian, over link i's chain columns, of the point of link i now at p.
  void PointJacobian(std::size_t i, const Eigen::Vector3d& p, Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const {
    const TreeLink& L = tree[i];
    J->resize(3, static_cast<Eigen::Index>(L.cols.size()));
    const Eigen::Vector3d r0 = p - o_G[0];
    for (int k = 0; k < 3; ++k) J->col(k) = Eigen::Vector3d::Unit(k).cross(r0);  // base angular velocity
    J->middleCols<3>(3).setIdentity();                                              // base linear velocity
    for (std::size_t k = 0; k < L.pins.size(); ++k) {
      const std::size_t j = static_cast<std::size_t>(L.pins[k]);
      J->col(static_cast<Eigen::Index>(6 + k)) = a_G[j].cross(p - o_G[j]);
    }
  }

  void MassMatrix(Eigen::MatrixXd* out) {
    const Eigen::Index n = static_cast<Eigen::Index>(state.getNU());
    out->setZero(n, n);
    for (std::size_t i = 0; i < tree.size(); ++i) {
      const TreeLink& L = tree[i];
      const Eigen::Vector3d c = o_G[i] + R_G[i] * L.com_B;
      const Eigen::Matrix3d I = R_G[i] * L.inertia_com_B * R_G[i].transpose();
      PointJacobian(i, c, &Jp);
      const Eigen::Index k = Jp.cols();
      Jw.setZero(3, k);
      Jw.leftCols<3>().setIdentity();
      for (std::size_t j = 0; j < L.pins.size(); ++j) Jw.col(static_cast<Eigen::Index>(6 + j)) = a_G[static_cast<std::size_t>(L.pins[j])];
      block.noalias() = Jw.transpose() * I * Jw;
      block.noalias() += L.mass * (Jp.transpose() * Jp);
      for (Eigen::Index r = 0; r < k; ++r)
        for (Eigen::Index cc = 0; cc < k; ++cc)
          (*out)(L.cols[static_cast<std::size_t>(r)], L.cols[static_cast<std::size_t>(cc)]) += block(r, cc);
    }
  }

  /// Copies a Simbody matrix into an Eigen one (column by column when it is not contiguous).
  static void CopyTo(const SimTK::Matrix& from, Eigen::MatrixXd* to) {
    const int rows = from.nrow(), cols = from.ncol();
    to->resize(rows, cols);
    for (int c = 0; c < cols; ++c) {
      const SimTK::VectorView col = from.col(c);
      if (col.hasContiguousData()) {
        to->col(c) = Eigen::Map<const Eigen::VectorXd>(&col[0], rows);
      } else {
        for (int r = 0; r < rows; ++r) (*to)(r, c) = col[r];
      }
    }
  }
  bool udot_valid{false};              // udot belongs to the current state and udot_h
  double udot_h{0.0};
  long steps{0};
  long evaluations{0};

  bool own_stepper() const { return integ == nullptr; }

  /// Inputs changed: the force cache and the acceleration of the current state are stale.
  void Restart() {
    if (own_stepper()) {
      // Rewriting one coordinate invalidates Position and every later stage through Simbody's
      // library code (State::invalidateAllCacheAtOrAbove, inline, must not be instantiated here:
      // Debian's Simbody then resolves its own calls to this copy and crashes).
      const SimTK::MobilizedBody& mb = servo_mobods.front();
      mb.setOneQ(state, SimTK::MobilizerQIndex(0), mb.getOneQ(state, SimTK::MobilizerQIndex(0)));
      udot_valid = false;
    } else {
      integ->reinitialize(SimTK::Stage::Dynamics, false);
    }
  }
  const SimTK::State& S() const { return own_stepper() ? state : integ->getState(); }
  double Time() const { return S().getTime(); }

  /// Generalized accelerations of the step of size h from the current state:
  ///   (M + J_a + h·D + h²·K) u̇ = f(q, u) − c(q, u) − h·K·u,
  /// M the mass matrix, f − c the applied minus velocity-dependent forces (Simbody's inverse
  /// dynamics at u̇ = 0), J_a the armature and D, K each servo's own damping and stiffness
  /// (diagonal, joint space), plus each contact sphere's own law through its point Jacobian
  /// (below). The velocity and position then advance as u⁺ = u + h·u̇, q⁺ = q + h·N(q)·u⁺:
  /// semi-implicit Euler, linearly implicit in the servo and contact terms (as MuJoCo's Euler
  /// integrator treats joint damping), so that neither the stiff servo poles on light links nor
  /// the friction below its transition velocity set the step.
  void Accelerations(double h) {
    if (udot_valid && udot_h == h) return;
    const SimTK::State& s = state;
    system.realize(s, SimTK::Stage::Dynamics);
    matter.calcResidualForceIgnoringConstraints(s, system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                                system.getRigidBodyForces(s, SimTK::Stage::Dynamics),
                                                SimTK::Vector(), residual);
    const int n = s.getNU();
    TreeFrames(s);
    MassMatrix(&A);
    b.resize(n);
    for (int c = 0; c < n; ++c) b[c] = -residual[c];
    const SimTK::Vector& u = s.getU();
    const SimTK::Vector& q = s.getQ();
    for (int i = 0; i < kNumServos; ++i) {
      double k = 0.0, d = 0.0;
      const int j = servo->u_index(i);
      servo->Torque(i, q[servo->q_index(i)], u[j], &k, &d);
      A(j, j) += joint_armature + h * d + h * h * k;
      b[j] -= h * k * u[j];
    }
    // Contacts: linearly implicit in each sphere's own force law, through the Jacobian J of the
    // body point at the contact: (J^T (h·B + h²·K·e_z^T) J) u̇ and −h·J^T K (J u)_z, B = −∂f/∂v
    // the damping and friction, K = −∂f/∂z the stiffness (as for the servos above).
    const auto& spheres = contact->spheres();
    Eigen::Matrix3d C;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      SimTK::Vec3 p(0);
      Eigen::Matrix3d B;
      Eigen::Vector3d K;
      if (!contact->Derivatives(s, i, &p, &B, &K)) continue;
      const std::size_t link = static_cast<std::size_t>(spheres[i].link);
      PointJacobian(link, Eigen::Vector3d(p[0], p[1], p[2]), &Jp);
      C = h * B;
      C.col(2) += h * h * K;
      block.noalias() = Jp.transpose() * C * Jp;
      const std::vector<int>& cols = tree[link].cols;
      double vz = 0.0;
      for (std::size_t c = 0; c < cols.size(); ++c) vz += Jp(2, static_cast<Eigen::Index>(c)) * u[cols[c]];
      const Eigen::VectorXd g = (h * vz) * (Jp.transpose() * K);
      for (std::size_t r = 0; r < cols.size(); ++r) {
        b[cols[r]] -= g[static_cast<Eigen::Index>(r)];
        for (std::size_t c = 0; c < cols.size(); ++c)
          A(cols[r], cols[c]) += block(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      }
    }
    lu.compute(A);
    const Eigen::VectorXd x = lu.solve(b);
    if (!x.allFinite()) throw std::runtime_error("semi-implicit step: singular iteration matrix");
    udot.resize(n);
    for (int j = 0; j < n; ++j) udot[j] = x[j];
    udot_valid = true;
    udot_h = h;
    ++evaluations;
  }

  void Step(double h) {
    Accelerations(h);
    SimTK::State& s = state;
    u_next = s.getU() + h * udot;
    matter.multiplyByN(s, false, u_next, qdot);
    q_next = s.getQ() + h * qdot;
    // The base's orientation quaternion (its first four coordinates) back to unit length.
    double norm = 0.0;
    for (int j = 0; j < 4; ++j) norm += q_next[base_q + j] * q_next[base_q + j];
    norm = std::sqrt(norm);
    for (int j = 0; j < 4; ++j) q_next[base_q + j] /= norm;
    // Written body by body through Simbody's library setters: State::updQ()/updU() are inline
    // and their copy compiled here does not match Debian's libSimTKcommon (it crashes inside the
    // library's own stage bookkeeping once instantiated in this binary).
    for (const BodyRange& r : ranges) {
      r.body.setQFromVector(s, q_next(r.q0, r.nq));
      r.body.setUFromVector(s, u_next(r.u0, r.nu));
    }
    s.setTime(s.getTime() + h);
    udot_valid = false;
    ++steps;
  }

  /// Fixed steps to exactly t_s; a remainder under 5 % of a step is merged into the last one.
  void StepTo(double t_s) {
    while (Time() < t_s - 1e-12) {
      double h = t_s - Time();
      if (h > 1.05 * step_s) h = step_s;
      Step(h);
    }
    system.realize(state, SimTK::Stage::Velocity);
  }
};

Multibody::Multibody(const Kinematics& kin, const MultibodySpec& spec, double gravity_mps2)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const RobotModel& model = kin.model();
  const ServoSpec& sv = spec.servo;
  m.gear_ratio = sv.gear_ratio;
  m.gravity_mps2 = gravity_mps2;
  m.has_rotors = sv.armature_model == "geared_rotor" && sv.armature_kgm2 > 0.0;
  SimTK::Force::Gravity(m.forces, m.matter, -SimTK::ZAxis, gravity_mps2);

  std::vector<bool> is_servo_link(model.links.size(), false);
  for (int j : kin.servo_joints()) is_servo_link[static_cast<std::size_t>(model.joints[static_cast<std::size_t>(j)].link)] = true;
  m.link_mobods.resize(model.links.size());
  std::vector<SimTK::MobilizedBody> by_joint(model.joints.size());
  std::vector<SimTK::MobilizedBody> rotor_by_joint(model.joints.size());
  // Each rotor's mass is taken out of the link that carries it, so that mass and COM stay the
  // URDF's.
  std::vector<ModelLink> mass_links = model.links;
  if (m.has_rotors) {
    for (std::size_t i = 0; i < model.links.size(); ++i) {
      if (!is_servo_link[i]) continue;
      ModelLink& P = mass_links[static_cast<std::size_t>(model.links[i].parent)];
      const V3 at = model.links[i].X_PJ.translation();
      const double m_new = P.mass_kg - sv.rotor_mass_kg;
      if (!(m_new > 0.0)) throw InputError("multibody.servo.rotor_mass_kg exceeds a link's mass");
      const V3 c_new = (P.mass_kg * P.com_L - sv.rotor_mass_kg * at) / m_new;
      auto shift = [](double mm, const V3& d) {
        return Mat3(mm * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
      };
      // I about the new COM: old body about c_new minus the point mass about c_new.
      P.inertia_com_L = P.inertia_com_L + shift(P.mass_kg, P.com_L - c_new) - shift(sv.rotor_mass_kg, at - c_new);
      P.mass_kg = m_new;
      P.com_L = c_new;
    }
  }
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const ModelLink& L = mass_links[i];
    Mat3 I_com = L.inertia_com_L;
    if (i > 0 && sv.armature_model == "link_inertia") {
      // J_a about the joint axis through the link origin (thin-disk triple keeps the inertia valid).
      I_com += sv.armature_kgm2 * (0.5 * Mat3::Identity() + 0.5 * L.axis_L * L.axis_L.transpose());
    }
    SimTK::Body::Rigid body(SimTK::MassProperties(L.mass_kg, ToSim(L.com_L), OriginInertia(L.mass_kg, L.com_L, I_com)));
    Impl::TreeLink tl;
    tl.mass = L.mass_kg;
    tl.com_B = L.com_L;
    tl.inertia_com_B = I_com;
    tl.axis_B = L.axis_L;
    if (L.parent >= 0) {
      tl.pins = m.tree[static_cast<std::size_t>(L.parent)].pins;
      tl.pins.push_back(static_cast<int>(i));
    }
    m.tree.push_back(tl);
    m.total_mass += L.mass_kg;
    if (L.parent < 0) {
      m.base = SimTK::MobilizedBody::Free(m.matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
      m.link_mobods[i] = m.base;
      continue;
    }
    const SimTK::Rotation R_axis(SimTK::UnitVec3(ToSim(L.axis_L)), SimTK::ZAxis);
    SimTK::MobilizedBody& parent = m.link_mobods[static_cast<std::size_t>(L.parent)];
    const SimTK::Transform X_PF = ToSim(L.X_PJ) * SimTK::Transform(R_axis);
    SimTK::MobilizedBody::Pin pin(parent, X_PF, body, SimTK::Transform(R_axis));
    m.link_mobods[i] = pin;
    by_joint[static_cast<std::size_t>(L.joint)] = pin;
    if (m.has_rotors && is_servo_link[i]) {
      // Rotor of inertia J_a/N² spinning at N·q̇ relative to the parent: kinetic energy ½·J_a·q̇².
      const double j_rotor = sv.armature_kgm2 / (sv.gear_ratio * sv.gear_ratio);
      SimTK::Body::Rigid rotor_body(SimTK::MassProperties(sv.rotor_mass_kg, SimTK::Vec3(0),
                                                          SimTK::Inertia(0.5 * j_rotor, 0.5 * j_rotor, j_rotor)));
      SimTK::MobilizedBody::Pin rotor(parent, X_PF, rotor_body, SimTK::Transform());
      rotor_by_joint[static_cast<std::size_t>(L.joint)] = rotor;
      SimTK::Vector coefficients(3);
      coefficients[0] = sv.gear_ratio;
      coefficients[1] = -1.0;
      coefficients[2] = 0.0;
      SimTK::Array_<SimTK::MobilizedBodyIndex> bodies(2);
      bodies[0] = pin.getMobilizedBodyIndex();
      bodies[1] = rotor.getMobilizedBodyIndex();
      SimTK::Array_<SimTK::MobilizerQIndex> coords(2, SimTK::MobilizerQIndex(0));
      SimTK::Constraint::CoordinateCoupler(m.matter, new SimTK::Function::Linear(coefficients), bodies, coords);
    }
  }
  for (int j : kin.servo_joints()) {
    m.servo_mobods.push_back(by_joint[static_cast<std::size_t>(j)]);
    if (m.has_rotors) m.rotor_mobods.push_back(rotor_by_joint[static_cast<std::size_t>(j)]);
  }
  m.servo = new ServoForce(m.servo_mobods, sv);
  SimTK::Force::Custom(m.forces, m.servo);

  const ContactSpec& cs = spec.contact;
  std::vector<SphereDef> spheres;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    int foot = -1;
    if (static_cast<int>(i) == kin.foot_link(Side::kRight)) foot = FootIndex(Side::kRight);
    if (static_cast<int>(i) == kin.foot_link(Side::kLeft)) foot = FootIndex(Side::kLeft);
    for (const ContactSphere& cs_i : model.links[i].spheres) {
      SphereDef d;
      d.body = m.link_mobods[i];
      d.link = static_cast<int>(i);
      d.centre_B = ToSim(cs_i.centre_L);
      d.radius = cs_i.radius_m;
      d.k = (4.0 / 3.0) * cs.stiffness_Pa * std::sqrt(cs_i.radius_m);
      d.foot = foot;
      spheres.push_back(d);
    }
  }
  m.contact = new ContactForce(std::move(spheres), cs);
  SimTK::Force::Custom(m.forces, m.contact);

  const ModelLink& torso = model.links[0];
  m.load = new TorsoLoad(m.base, ToSim(torso.com_L), torso.mass_kg, gravity_mps2);
  SimTK::Force::Custom(m.forces, m.load);

  const ModelFrame& imu = model.Frame(spec.names.imu_link);
  if (imu.link != 0) throw InputError("multibody.names.imu_link must be fixed on the torso");
  m.imu_station_B = ToSim(V3(imu.X_LF.translation()));
  m.R_B_imu = ToSim(imu.X_LF).R();

  m.system.realizeTopology();
  m.state = m.system.getDefaultState();
  m.system.realizeModel(m.state);
  m.servo->SetIndices(m.state);
  const IntegratorSpec& is = spec.integrator;
  const bool semi_implicit = is.method == "semi_implicit";
  if (sv.armature_model == "joint_space" && !semi_implicit) {
    throw InputError(
        "multibody.servo.armature_model: joint_space needs multibody.integrator.method semi_implicit "
        "(Simbody's integrators have no mass-matrix armature)");
  }
  if (semi_implicit && m.has_rotors) {
    throw InputError(
        "multibody.integrator.method: semi_implicit handles no constraints; use armature_model joint_space "
        "instead of geared_rotor");
  }
  if (semi_implicit) {
    m.step_s = is.step_s;
    m.joint_armature = sv.armature_model == "joint_space" ? sv.armature_kgm2 : 0.0;
    for (const SimTK::MobilizedBody& mb : m.link_mobods)
      m.ranges.push_back({mb, mb.getFirstQIndex(m.state), mb.getNumQ(m.state), mb.getFirstUIndex(m.state),
                          mb.getNumU(m.state)});
    m.base_q = m.base.getFirstQIndex(m.state);
    for (Impl::TreeLink& tl : m.tree) {
      const int u0 = m.base.getFirstUIndex(m.state);
      for (int k = 0; k < 6; ++k) tl.cols.push_back(u0 + k);
      for (int j : tl.pins) tl.cols.push_back(m.link_mobods[static_cast<std::size_t>(j)].getFirstUIndex(m.state));
    }
    if (m.base.getNumQ(m.state) != 7) throw std::logic_error("gtx3 multibody: the base must use a quaternion");
    return;
  }
  if (is.method == "rkm") {
    m.integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(m.system);
  } else if (is.method == "rk3") {
    m.integ = std::make_unique<SimTK::RungeKutta3Integrator>(m.system);
  } else if (is.method == "see2") {
    m.integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(m.system);
  } else {
    m.integ = std::make_unique<SimTK::CPodesIntegrator>(m.system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  }
  m.integ->setAccuracy(is.accuracy);
  m.integ->setAllowInterpolation(true);
  if (is.max_step_s > 0.0) m.integ->setMaximumStepSize(is.max_step_s);
  if (is.constraint_tolerance > 0.0) m.integ->setConstraintTolerance(is.constraint_tolerance);
}

Multibody::~Multibody() = default;

void Multibody::SetState(double t_s, const Iso3& X_WT, const V3& omega_W, const V3& v_W, const JointVector& q,
                         const JointVector& qdot) {
  Impl& m = *impl_;
  m.state = m.system.getDefaultState();
  m.state.setTime(t_s);
  m.base.setQToFitTransform(m.state, ToSim(X_WT));
  m.base.setUToFitVelocity(m.state, SimTK::SpatialVec(ToSim(omega_W), ToSim(v_W)));
  for (int i = 0; i < kNumServos; ++i) {
    m.servo_mobods[static_cast<std::size_t>(i)].setOneQ(m.state, SimTK::MobilizerQIndex(0), q[i]);
    m.servo_mobods[static_cast<std::size_t>(i)].setOneU(m.state, SimTK::MobilizerUIndex(0), qdot[i]);
    if (m.has_rotors) {
      m.rotor_mobods[static_cast<std::size_t>(i)].setOneQ(m.state, SimTK::MobilizerQIndex(0), m.gear_ratio * q[i]);
      m.rotor_mobods[static_cast<std::size_t>(i)].setOneU(m.state, SimTK::MobilizerUIndex(0), m.gear_ratio * qdot[i]);
    }
  }
  m.servo->target_ = q;
  m.servo->scale_.setOnes();
  m.load->push_W_ = SimTK::Vec3(0);
  m.load->dm_ = 0.0;
  m.load->com_shift_B_ = SimTK::Vec3(0);
  m.contact->friction_scale_ = 1.0;
  counters_ = PlantCounters{};
  if (m.own_stepper()) {
    m.system.realizeModel(m.state);
    m.system.realize(m.state, SimTK::Stage::Velocity);
    m.udot_valid = false;
    m.steps = 0;
    m.evaluations = 0;
    return;
  }
  // Realization counts survive initialize(): without the reset an episode's counters would
  // depend on the episodes the same plant ran before it.
  m.integ->resetAllStatistics();
  m.integ->initialize(m.state);
}

SolverStatus Multibody::StepTo(double report_s, double hard_s) {
  const double t_s = report_s;
  Impl& m = *impl_;
  try {
    if (m.own_stepper()) {
      m.StepTo(t_s);  // fixed steps land on t_s exactly: nothing to interpolate
    } else {
    int guard = 0;
    constexpr int kMaxCalls = 100000;
    while (m.integ->getTime() < t_s - 1e-12) {
      m.integ->stepTo(t_s, hard_s);
      if (m.integ->isSimulationOver() || ++guard > kMaxCalls) return SolverStatus::kFailure;
    }
    }
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return SolverStatus::kFailure;
  }
  const SimTK::State& s = m.S();
  for (int i = 0; i < s.getNQ(); ++i)
    if (!std::isfinite(s.getQ()[i])) return SolverStatus::kNonFinite;
  for (int i = 0; i < s.getNU(); ++i)
    if (!std::isfinite(s.getU()[i])) return SolverStatus::kNonFinite;
  if (m.own_stepper()) {
    counters_.integrator_steps = m.steps;
    counters_.rhs_evaluations = m.evaluations;
  } else {
    counters_.integrator_steps = m.integ->getNumStepsTaken();
    counters_.rhs_evaluations = m.integ->getNumRealizations();
  }
  return SolverStatus::kOk;
}

double Multibody::time_s() const { return impl_->Time(); }

std::pair<double, double> Multibody::JointSpaceModelMismatch() const {
  Impl& m = *impl_;
  if (!m.own_stepper()) throw std::logic_error("JointSpaceModelMismatch: semi_implicit stepper only");
  const SimTK::State& s = m.state;
  m.system.realize(s, SimTK::Stage::Position);
  m.TreeFrames(s);
  Eigen::MatrixXd own, simbody;
  m.MassMatrix(&own);
  m.matter.calcM(s, m.M);
  Impl::CopyTo(m.M, &simbody);
  const double dm = (own - simbody).cwiseAbs().maxCoeff();
  double dj = 0.0;
  for (const SphereDef& d : m.contact->spheres()) {
    const SimTK::Vec3 p = d.body.getBodyTransform(s) * d.centre_B;
    m.PointJacobian(static_cast<std::size_t>(d.link), Eigen::Vector3d(p[0], p[1], p[2]), &m.Jp);
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(3, own.cols());
    const std::vector<int>& cols = m.tree[static_cast<std::size_t>(d.link)].cols;
    for (std::size_t c = 0; c < cols.size(); ++c) full.col(cols[c]) = m.Jp.col(static_cast<Eigen::Index>(c));
    SimTK::Array_<SimTK::MobilizedBodyIndex> body(1, d.body.getMobilizedBodyIndex());
    SimTK::Array_<SimTK::Vec3> station(1, d.centre_B);
    m.matter.calcStationJacobian(s, body, station, m.JS);
    Eigen::MatrixXd ref;
    Impl::CopyTo(m.JS, &ref);
    dj = std::max(dj, (full - ref).cwiseAbs().maxCoeff());
  }
  return {dm, dj};
}

void Multibody::SetServoTargets(const JointVector& q_cmd) {
  impl_->servo->target_ = q_cmd;
  impl_->Restart();
  ++counters_.reinitialisations;
}
void Multibody::SetServoTorqueScale(const JointVector& scale) {
  impl_->servo->scale_ = scale;
  impl_->Restart();
}
void Multibody::SetPushForce(const V3& force_W) {
  impl_->load->push_W_ = ToSim(force_W);
  impl_->Restart();
}
void Multibody::SetModelError(double dm_kg, const V3& at_T, const V3& com_shift_T) {
  impl_->load->dm_ = dm_kg;
  impl_->load->dm_at_B_ = ToSim(at_T);
  impl_->load->com_shift_B_ = ToSim(com_shift_T);
  impl_->Restart();
}
void Multibody::SetFrictionScale(double scale) {
  impl_->contact->friction_scale_ = scale;
  impl_->Restart();
}

JointVector Multibody::q() const {
  JointVector out;
  for (int i = 0; i < kNumServos; ++i)
    out[i] = impl_->servo_mobods[static_cast<std::size_t>(i)].getOneQ(impl_->S(), SimTK::MobilizerQIndex(0));
  return out;
}
JointVector Multibody::qdot() const {
  JointVector out;
  for (int i = 0; i < kNumServos; ++i)
    out[i] = impl_->servo_mobods[static_cast<std::size_t>(i)].getOneU(impl_->S(), SimTK::MobilizerUIndex(0));
  return out;
}
Iso3 Multibody::TorsoPose() const { return FromSim(impl_->base.getBodyTransform(impl_->S())); }
Iso3 Multibody::LinkPose(int model_link) const {
  return FromSim(impl_->link_mobods[static_cast<std::size_t>(model_link)].getBodyTransform(impl_->S()));
}
V3 Multibody::Com() const {
  return FromSim(impl_->matter.calcSystemMassCenterLocationInGround(impl_->S()));
}
V3 Multibody::ComVelocity() const {
  return FromSim(impl_->matter.calcSystemMassCenterVelocityInGround(impl_->S()));
}
double Multibody::TotalMass() const { return impl_->matter.calcSystemMass(impl_->S()); }

ImuIdeal Multibody::Imu() const {
  Impl& m = *impl_;
  const SimTK::State& s = m.S();
  SimTK::Vec3 a_G(0);
  if (m.own_stepper()) {
    // The acceleration of the next step from this state (computed once, reused by the step).
    m.Accelerations(m.step_s);
    const SimTK::MobilizedBodyIndex b = m.base.getMobilizedBodyIndex();
    a_G = m.matter.multiplyByStationJacobian(s, b, m.imu_station_B, m.udot) +
          m.matter.calcBiasForStationJacobian(s, b, m.imu_station_B);
  } else {
    m.system.realize(s, SimTK::Stage::Acceleration);
    a_G = m.base.findStationAccelerationInGround(s, m.imu_station_B);
  }
  const SimTK::Rotation R_GI = m.base.getBodyRotation(s) * m.R_B_imu;
  const SimTK::Vec3 w_G = m.base.getBodyAngularVelocity(s);
  const SimTK::Vec3 g_G(0, 0, -m.gravity_mps2);
  ImuIdeal out;
  out.gyro_radps = FromSim(~R_GI * w_G);
  out.specific_force_mps2 = FromSim(~R_GI * (a_G - g_G));
  return out;
}

void Multibody::Contacts(std::vector<SphereContact>* out) const {
  const Impl& m = *impl_;
  const SimTK::State& s = m.S();
  m.system.realize(s, SimTK::Stage::Velocity);
  out->clear();
  SimTK::Vec3 p(0), f(0);
  const auto& spheres = m.contact->spheres();
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (!m.contact->SphereForce(s, i, &p, &f)) continue;
    SphereContact c;
    c.point_W = FromSim(p);
    c.force_W = FromSim(f);
    c.foot = spheres[i].foot;
    out->push_back(c);
  }
}

}  // namespace gaitproof::gtx3
