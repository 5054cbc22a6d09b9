#include "plants/gtx3/multibody.h"

#include <Simbody.h>

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "plants/gtx3/servo_law.h"
#include "plants/gtx3/tree_dynamics.h"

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
  /// damping d = −∂τ/∂u (servo_law.h).
  double Torque(int i, double q, double u, double* k, double* d) const {
    return ServoTorque(spec_, target_[i], scale_[i], q, u, k, d);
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
  Eigen::Vector3d centre_L{Eigen::Vector3d::Zero()};  ///< the same point, for the own stepper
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
  Eigen::Vector3d Law(double k, double pen, const Eigen::Vector3d& v) const {
    const double pen_rate = -v[2];
    const double fn = std::max(0.0, k * std::pow(pen, 1.5) * (1.0 + 1.5 * spec_.dissipation_s_per_m * pen_rate));
    Eigen::Vector3d f(0.0, 0.0, fn);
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
  SimTK::Vec3 Law(double k, double pen, const SimTK::Vec3& v) const {
    const Eigen::Vector3d f = Law(k, pen, Eigen::Vector3d(v[0], v[1], v[2]));
    return SimTK::Vec3(f[0], f[1], f[2]);
  }

  /// The law's force and its derivatives at a contact: B = −∂f/∂v (3×3) and K = −∂f/∂z (the
  /// force change per unit lift of the sphere, 3×1), by forward differences.
  Eigen::Vector3d Derivatives(double k, double pen, const Eigen::Vector3d& v, Eigen::Matrix3d* B,
                              Eigen::Vector3d* K) const {
    const Eigen::Vector3d f0 = Law(k, pen, v);
    const double dv = 1e-3 * spec_.transition_velocity_mps;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d v1 = v;
      v1[j] += dv;
      B->col(j) = -(Law(k, pen, v1) - f0) / dv;
    }
    const double dz = 1e-3 * pen;
    *K = (Law(k, pen + dz, v) - f0) / dz;  // lifting by dz reduces the penetration by dz
    return f0;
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

  Eigen::Vector3d com_B() const { return Eigen::Vector3d(com_B_[0], com_B_[1], com_B_[2]); }
  double torso_mass() const { return torso_mass_; }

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
  Eigen::Matrix3d R_B_imu_L{Eigen::Matrix3d::Identity()};  // the same rotation
  double gear_ratio{1.0};
  double total_mass{0.0};
  bool has_rotors{false};
  double gravity_mps2{0.0};

  // Semi-implicit stepper (integrator.method semi_implicit). It keeps its own state (q, u, t)
  // and its own dynamics of the same tree (TreeDynamics, built from the bodies and mass
  // properties given to Simbody); Simbody's state is written from it only for the test oracles.
  double step_s{0.0};
  double max_velocity_change{10.0};
  static constexpr int kMaxStepSplits = 3;  ///< down to step_s / 64
  double joint_armature{0.0};          // added to each servo joint's diagonal of M
  struct BodyRange {
    SimTK::MobilizedBody body;
    int q0, nq, u0, nu;
  };
  std::vector<BodyRange> ranges;       // each mobilized body's slice of q and u
  std::unique_ptr<TreeDynamics> tree;
  double t_own{0.0};
  TreeVector q_own, u_own, u_next, q_next, qdot, udot, b, g;
  TreeMatrix A, block;
  Eigen::PartialPivLU<TreeMatrix> lu;  // friction makes the matrix unsymmetric
  ChainJacobian Jp;
  SimTK::Matrix M, JS;
  SimTK::Vector residual;

  /// One loaded sphere of the current state: contact point, the law's derivatives.
  struct ActiveContact {
    int sphere{0};
    Eigen::Vector3d p{Eigen::Vector3d::Zero()};
    Eigen::Matrix3d B{Eigen::Matrix3d::Zero()};
    Eigen::Vector3d K{Eigen::Vector3d::Zero()};
  };
  std::vector<ActiveContact> active;   // capacity: every sphere (reserved once)
  std::array<double, kNumServos> servo_k{}, servo_d{};  // each servo's own stiffness and damping now

  bool udot_valid{false};              // udot belongs to the current state and udot_h
  double udot_h{0.0};
  long steps{0};
  long evaluations{0};

  bool own_stepper() const { return integ == nullptr; }

  // Construction (Multibody::Multibody, in this order).
  SimTK::MobilizedBody AddRotor(SimTK::MobilizedBody& parent, const SimTK::Transform& X_PF,
                                const SimTK::MobilizedBody::Pin& pin, const ServoSpec& sv);
  void BuildBodies(const Kinematics& kin, const ServoSpec& sv, std::vector<TreeBody>* tree_bodies);
  void AddForces(const Kinematics& kin, const MultibodySpec& spec);
  void SetUpOwnStepper(const MultibodySpec& spec, const std::vector<TreeBody>& tree_bodies);
  void SetUpSimbodyIntegrator(const IntegratorSpec& is);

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

  /// Inputs changed: the acceleration of the current state is stale.
  void Restart() {
    if (own_stepper()) {
      udot_valid = false;
    } else {
      integ->reinitialize(SimTK::Stage::Dynamics, false);
    }
  }
  const SimTK::State& S() const { return own_stepper() ? state : integ->getState(); }
  double Time() const { return own_stepper() ? t_own : S().getTime(); }

  /// The own stepper's state into Simbody's (the oracles compare the two at the same state).
  /// Written body by body through Simbody's library setters: State::updQ()/updU() are inline
  /// and their copy compiled here does not match Debian's libSimTKcommon (it crashes inside the
  /// library's own stage bookkeeping once instantiated in this binary).
  void SyncSimbody() {
    SimTK::Vector qs(tree->nq()), us(tree->nu());
    for (int i = 0; i < tree->nq(); ++i) qs[i] = q_own[i];
    for (int i = 0; i < tree->nu(); ++i) us[i] = u_own[i];
    for (const BodyRange& r : ranges) {
      r.body.setQFromVector(state, qs(r.q0, r.nq));
      r.body.setUFromVector(state, us(r.u0, r.nu));
    }
    state.setTime(t_own);
  }
  /// Simbody's state into the own stepper's (at SetState).
  void SyncOwn() {
    const SimTK::Vector& qs = state.getQ();
    const SimTK::Vector& us = state.getU();
    q_own.resize(tree->nq());
    u_own.resize(tree->nu());
    for (int i = 0; i < tree->nq(); ++i) q_own[i] = qs[i];
    for (int i = 0; i < tree->nu(); ++i) u_own[i] = us[i];
    tree->SetState(q_own, u_own);
    t_own = state.getTime();
  }

  /// Sphere i at the own state: penetration, ground contact point, velocity of the body's
  /// material point there. False: no contact.
  bool OwnSphere(std::size_t i, double* pen, Eigen::Vector3d* p, Eigen::Vector3d* v) const {
    const SphereDef& d = contact->spheres()[i];
    const Eigen::Vector3d c = tree->origin(d.link) + tree->R(d.link) * d.centre_L;
    *pen = d.radius - c.z();
    if (*pen <= 0.0) return false;
    *p = Eigen::Vector3d(c.x(), c.y(), 0.0);
    *v = tree->PointVelocity(d.link, *p);
    return true;
  }

  /// Every applied load at the own state (gravity, servos, contacts, torso loads) into the
  /// tree, the servos' own stiffness and damping into servo_k, servo_d, and the loaded spheres
  /// into `active`; b = f − c(q, u).
  void OwnForces() {
    TreeDynamics& td = *tree;
    td.ClearLoads();
    td.AddGravity(gravity_mps2);
    for (int i = 0; i < kNumServos; ++i) {
      const int j = servo->u_index(i);
      const std::size_t k = static_cast<std::size_t>(i);
      td.AddGeneralizedForce(j, servo->Torque(i, q_own[servo->q_index(i)], u_own[j], &servo_k[k], &servo_d[k]));
    }
    const auto& spheres = contact->spheres();
    active.clear();
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      double pen = 0.0;
      Eigen::Vector3d p, v;
      if (!OwnSphere(i, &pen, &p, &v)) continue;
      ActiveContact a;
      a.sphere = static_cast<int>(i);
      a.p = p;
      const Eigen::Vector3d f = contact->Derivatives(spheres[i].k, pen, v, &a.B, &a.K);
      td.AddForce(spheres[i].link, p, f);
      active.push_back(a);
    }
    const Eigen::Vector3d& o = td.origin(0);
    const Eigen::Matrix3d& R = td.R(0);
    const Eigen::Vector3d com = o + R * load->com_B();
    if (load->push_W_.norm() > 0.0) td.AddForce(0, com, FromSim(load->push_W_));
    if (load->dm_ != 0.0) td.AddForce(0, o + R * FromSim(load->dm_at_B_), V3(0, 0, -load->dm_ * gravity_mps2));
    if (load->com_shift_B_.norm() > 0.0) {
      const V3 w(0, 0, -load->torso_mass() * gravity_mps2);
      td.AddForce(0, com + R * FromSim(load->com_shift_B_), w);
      td.AddForce(0, com, -w);
    }
    td.GeneralizedForces(&b);
  }

  /// Generalized accelerations of the step of size h from the current state:
  ///   (M + J_a + h·D + h²·K) u̇ = f(q, u) − c(q, u) − h·K·u,
  /// M the mass matrix, f − c the applied minus velocity-dependent forces, J_a the armature and
  /// D, K each servo's own damping and stiffness (diagonal, joint space), plus each contact
  /// sphere's own law through its point Jacobian (below). The velocity and position then
  /// advance as u⁺ = u + h·u̇, q⁺ = q + h·N(q)·u⁺: semi-implicit Euler, linearly implicit in
  /// the servo and contact terms (as MuJoCo's Euler integrator treats joint damping), so that
  /// neither the stiff servo poles on light links nor the friction below its transition
  /// velocity set the step.
  void Accelerations(double h) {
    if (udot_valid && udot_h == h) return;
    OwnForces();
    tree->MassMatrix(&A);
    for (int i = 0; i < kNumServos; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      const double k = servo_k[s], d = servo_d[s];
      const int j = servo->u_index(i);
      A(j, j) += joint_armature + h * d + h * h * k;
      b[j] -= h * k * u_own[j];
    }
    // Contacts: linearly implicit in each sphere's own force law, through the Jacobian J of the
    // body point at the contact: (J^T (h·B + h²·K·e_z^T) J) u̇ and −h·J^T K (J u)_z, B = −∂f/∂v
    // the damping and friction, K = −∂f/∂z the stiffness (as for the servos above).
    const auto& spheres = contact->spheres();
    Eigen::Matrix3d C;
    for (const ActiveContact& a : active) {
      const int link = spheres[static_cast<std::size_t>(a.sphere)].link;
      tree->PointJacobian(link, a.p, &Jp);
      C = h * a.B;
      C.col(2) += h * h * a.K;
      const int nc = tree->chain_size(link);
      block.noalias() = Jp.transpose() * C * Jp;
      double vz = 0.0;
      for (int c = 0; c < nc; ++c) vz += Jp(2, c) * u_own[tree->chain_column(link, c)];
      g.noalias() = (h * vz) * (Jp.transpose() * a.K);
      for (int r = 0; r < nc; ++r) {
        const int rr = tree->chain_column(link, r);
        b[rr] -= g[r];
        for (int c = 0; c < nc; ++c) A(rr, tree->chain_column(link, c)) += block(r, c);
      }
    }
    lu.compute(A);
    udot.noalias() = lu.solve(b);
    if (!udot.allFinite()) throw std::runtime_error("semi-implicit step: singular iteration matrix");
    udot_valid = true;
    udot_h = h;
    ++evaluations;
  }

  void Step(double h, int depth = 0) {
    Accelerations(h);
    // A step whose velocity change no servo or contact can produce is the linearisation failing
    // (seen at a hard landing): take it as quarter steps from the same state instead.
    if ((h * udot).cwiseAbs().maxCoeff() > max_velocity_change) {
      if (depth >= kMaxStepSplits) {
        throw std::runtime_error("semi-implicit step: velocity change beyond integrator.max_velocity_change at t = " +
                                 std::to_string(t_own) + " s even at step " + std::to_string(h) + " s");
      }
      for (int k = 0; k < 4; ++k) Step(0.25 * h, depth + 1);
      return;
    }
    u_next = u_own + h * udot;
    tree->Qdot(u_next, &qdot);
    q_next = q_own + h * qdot;
    // The base's orientation quaternion (its first four coordinates) back to unit length.
    q_next.head<4>() /= q_next.head<4>().norm();
    q_own = q_next;
    u_own = u_next;
    tree->SetState(q_own, u_own);
    t_own += h;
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
  }
};

namespace {

/// Each rotor's mass taken out of the link that carries it (geared_rotor), so that mass and
/// COM stay the URDF's; the model's links otherwise.
std::vector<ModelLink> MassLinks(const RobotModel& model, const std::vector<bool>& is_servo_link, const ServoSpec& sv,
                                 bool has_rotors) {
  std::vector<ModelLink> mass_links = model.links;
  if (!has_rotors) return mass_links;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    if (!is_servo_link[i]) continue;
    ModelLink& P = mass_links[static_cast<std::size_t>(model.links[i].parent)];
    const V3 at = model.links[i].X_PJ.translation();
    const double m_new = P.mass_kg - sv.rotor_mass_kg;
    if (!(m_new > 0.0)) throw InputError("multibody.servo.rotor_mass_kg exceeds a link's mass");
    const V3 c_new = (P.mass_kg * P.com_L - sv.rotor_mass_kg * at) / m_new;
    auto shift = [](double mm, const V3& d) { return Mat3(mm * (d.squaredNorm() * Mat3::Identity() - d * d.transpose())); };
    // I about the new COM: old body about c_new minus the point mass about c_new.
    P.inertia_com_L = P.inertia_com_L + shift(P.mass_kg, P.com_L - c_new) - shift(sv.rotor_mass_kg, at - c_new);
    P.mass_kg = m_new;
    P.com_L = c_new;
  }
  return mass_links;
}

}  // namespace

/// The rotor of servo link `pin` (geared_rotor): inertia J_a/N² spinning at N·q̇ relative to
/// the parent, kinetic energy ½·J_a·q̇², coupled to the pin by a constraint.
SimTK::MobilizedBody Multibody::Impl::AddRotor(SimTK::MobilizedBody& parent, const SimTK::Transform& X_PF,
                                               const SimTK::MobilizedBody::Pin& pin, const ServoSpec& sv) {
  const double j_rotor = sv.armature_kgm2 / (sv.gear_ratio * sv.gear_ratio);
  SimTK::Body::Rigid rotor_body(
      SimTK::MassProperties(sv.rotor_mass_kg, SimTK::Vec3(0), SimTK::Inertia(0.5 * j_rotor, 0.5 * j_rotor, j_rotor)));
  SimTK::MobilizedBody::Pin rotor(parent, X_PF, rotor_body, SimTK::Transform());
  SimTK::Vector coefficients(3);
  coefficients[0] = sv.gear_ratio;
  coefficients[1] = -1.0;
  coefficients[2] = 0.0;
  SimTK::Array_<SimTK::MobilizedBodyIndex> bodies(2);
  bodies[0] = pin.getMobilizedBodyIndex();
  bodies[1] = rotor.getMobilizedBodyIndex();
  SimTK::Array_<SimTK::MobilizerQIndex> coords(2, SimTK::MobilizerQIndex(0));
  SimTK::Constraint::CoordinateCoupler(matter, new SimTK::Function::Linear(coefficients), bodies, coords);
  return rotor;
}

/// One mobilized body per model link (a free base, a pin per joint, rotors per armature_model)
/// and the same tree for the semi-implicit stepper (its bodies appended to `tree_bodies`).
void Multibody::Impl::BuildBodies(const Kinematics& kin, const ServoSpec& sv, std::vector<TreeBody>* tree_bodies) {
  const RobotModel& model = kin.model();
  std::vector<bool> is_servo_link(model.links.size(), false);
  for (int j : kin.servo_joints()) is_servo_link[static_cast<std::size_t>(model.joints[static_cast<std::size_t>(j)].link)] = true;
  link_mobods.resize(model.links.size());
  std::vector<SimTK::MobilizedBody> by_joint(model.joints.size());
  std::vector<SimTK::MobilizedBody> rotor_by_joint(model.joints.size());
  const std::vector<ModelLink> mass_links = MassLinks(model, is_servo_link, sv, has_rotors);
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const ModelLink& L = mass_links[i];
    Mat3 I_com = L.inertia_com_L;
    if (i > 0 && sv.armature_model == "link_inertia") {
      // J_a about the joint axis through the link origin (thin-disk triple keeps the inertia valid).
      I_com += sv.armature_kgm2 * (0.5 * Mat3::Identity() + 0.5 * L.axis_L * L.axis_L.transpose());
    }
    SimTK::Body::Rigid body(SimTK::MassProperties(L.mass_kg, ToSim(L.com_L), OriginInertia(L.mass_kg, L.com_L, I_com)));
    TreeBody tb;
    tb.parent = L.parent;
    if (L.parent >= 0) tb.X_PB = L.X_PJ;
    tb.axis_B = L.axis_L;
    tb.mass = L.mass_kg;
    tb.com_B = L.com_L;
    tb.inertia_com_B = I_com;
    tree_bodies->push_back(tb);
    total_mass += L.mass_kg;
    if (L.parent < 0) {
      base = SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
      link_mobods[i] = base;
      continue;
    }
    const SimTK::Rotation R_axis(SimTK::UnitVec3(ToSim(L.axis_L)), SimTK::ZAxis);
    SimTK::MobilizedBody& parent = link_mobods[static_cast<std::size_t>(L.parent)];
    const SimTK::Transform X_PF = ToSim(L.X_PJ) * SimTK::Transform(R_axis);
    SimTK::MobilizedBody::Pin pin(parent, X_PF, body, SimTK::Transform(R_axis));
    link_mobods[i] = pin;
    by_joint[static_cast<std::size_t>(L.joint)] = pin;
    if (has_rotors && is_servo_link[i]) rotor_by_joint[static_cast<std::size_t>(L.joint)] = AddRotor(parent, X_PF, pin, sv);
  }
  for (int j : kin.servo_joints()) {
    servo_mobods.push_back(by_joint[static_cast<std::size_t>(j)]);
    if (has_rotors) rotor_mobods.push_back(rotor_by_joint[static_cast<std::size_t>(j)]);
  }
}

/// The force elements (servos, contact spheres, torso loads, in that order) and the IMU frame.
void Multibody::Impl::AddForces(const Kinematics& kin, const MultibodySpec& spec) {
  const RobotModel& model = kin.model();
  servo = new ServoForce(servo_mobods, spec.servo);
  SimTK::Force::Custom(forces, servo);

  const ContactSpec& cs = spec.contact;
  std::vector<SphereDef> spheres;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    int foot = -1;
    if (static_cast<int>(i) == kin.foot_link(Side::kRight)) foot = FootIndex(Side::kRight);
    if (static_cast<int>(i) == kin.foot_link(Side::kLeft)) foot = FootIndex(Side::kLeft);
    for (const ContactSphere& cs_i : model.links[i].spheres) {
      SphereDef d;
      d.body = link_mobods[i];
      d.link = static_cast<int>(i);
      d.centre_B = ToSim(cs_i.centre_L);
      d.centre_L = cs_i.centre_L;
      d.radius = cs_i.radius_m;
      d.k = (4.0 / 3.0) * cs.stiffness_Pa * std::sqrt(cs_i.radius_m);
      d.foot = foot;
      spheres.push_back(d);
    }
  }
  contact = new ContactForce(std::move(spheres), cs);
  SimTK::Force::Custom(forces, contact);

  const ModelLink& torso = model.links[0];
  load = new TorsoLoad(base, ToSim(torso.com_L), torso.mass_kg, gravity_mps2);
  SimTK::Force::Custom(forces, load);

  const ModelFrame& imu = model.Frame(spec.names.imu_link);
  if (imu.link != 0) throw InputError("multibody.names.imu_link must be fixed on the torso");
  imu_station_B = ToSim(V3(imu.X_LF.translation()));
  R_B_imu = ToSim(imu.X_LF).R();
  R_B_imu_L = imu.X_LF.linear();
}

/// integrator.method semi_implicit: the own stepper over `tree_bodies` (Simbody's coordinate
/// layout checked to be the one it assumes).
void Multibody::Impl::SetUpOwnStepper(const MultibodySpec& spec, const std::vector<TreeBody>& tree_bodies) {
  const IntegratorSpec& is = spec.integrator;
  step_s = is.step_s;
  max_velocity_change = is.max_velocity_change;
  joint_armature = spec.servo.armature_model == "joint_space" ? spec.servo.armature_kgm2 : 0.0;
  for (const SimTK::MobilizedBody& mb : link_mobods)
    ranges.push_back({mb, mb.getFirstQIndex(state), mb.getNumQ(state), mb.getFirstUIndex(state), mb.getNumU(state)});
  // The own stepper's coordinates are Simbody's: the base's seven and six, then one per pin in
  // link order.
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const BodyRange& r = ranges[i];
    const int q0 = i == 0 ? 0 : 6 + static_cast<int>(i);
    const int u0 = i == 0 ? 0 : 5 + static_cast<int>(i);
    if (r.q0 != q0 || r.u0 != u0 || r.nq != (i == 0 ? 7 : 1) || r.nu != (i == 0 ? 6 : 1))
      throw std::logic_error("gtx3 multibody: unexpected Simbody coordinate layout");
  }
  tree = std::make_unique<TreeDynamics>(tree_bodies);
  active.reserve(contact->spheres().size());
  A.resize(tree->nu(), tree->nu());
  lu = Eigen::PartialPivLU<TreeMatrix>(tree->nu());
  if (base.getNumQ(state) != 7) throw std::logic_error("gtx3 multibody: the base must use a quaternion");
}

/// integrator.method cpodes, rkm, rk3 or see2: Simbody's error-controlled integrator.
void Multibody::Impl::SetUpSimbodyIntegrator(const IntegratorSpec& is) {
  if (is.method == "rkm") {
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  } else if (is.method == "rk3") {
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  } else if (is.method == "see2") {
    integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
  } else {
    integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  }
  integ->setAccuracy(is.accuracy);
  integ->setAllowInterpolation(true);
  if (is.max_step_s > 0.0) integ->setMaximumStepSize(is.max_step_s);
  if (is.constraint_tolerance > 0.0) integ->setConstraintTolerance(is.constraint_tolerance);
}

Multibody::Multibody(const Kinematics& kin, const MultibodySpec& spec, double gravity_mps2)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const ServoSpec& sv = spec.servo;
  m.gear_ratio = sv.gear_ratio;
  m.gravity_mps2 = gravity_mps2;
  m.has_rotors = sv.armature_model == "geared_rotor" && sv.armature_kgm2 > 0.0;
  SimTK::Force::Gravity(m.forces, m.matter, -SimTK::ZAxis, gravity_mps2);
  std::vector<TreeBody> tree_bodies;   // the same tree for the semi-implicit stepper
  m.BuildBodies(kin, sv, &tree_bodies);
  m.AddForces(kin, spec);

  m.system.realizeTopology();
  m.state = m.system.getDefaultState();
  m.system.realizeModel(m.state);
  m.servo->SetIndices(m.state);
  const bool semi_implicit = spec.integrator.method == "semi_implicit";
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
    m.SetUpOwnStepper(spec, tree_bodies);
  } else {
    m.SetUpSimbodyIntegrator(spec.integrator);
  }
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
    m.SyncOwn();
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
  if (m.own_stepper()) {
    if (!m.q_own.allFinite() || !m.u_own.allFinite()) return SolverStatus::kNonFinite;
    counters_.integrator_steps = m.steps;
    counters_.rhs_evaluations = m.evaluations;
    return SolverStatus::kOk;
  }
  const SimTK::State& s = m.S();
  for (int i = 0; i < s.getNQ(); ++i)
    if (!std::isfinite(s.getQ()[i])) return SolverStatus::kNonFinite;
  for (int i = 0; i < s.getNU(); ++i)
    if (!std::isfinite(s.getU()[i])) return SolverStatus::kNonFinite;
  counters_.integrator_steps = m.integ->getNumStepsTaken();
  counters_.rhs_evaluations = m.integ->getNumRealizations();
  return SolverStatus::kOk;
}

double Multibody::time_s() const { return impl_->Time(); }

std::pair<double, double> Multibody::JointSpaceModelMismatch() const {
  Impl& m = *impl_;
  if (!m.own_stepper()) throw std::logic_error("JointSpaceModelMismatch: semi_implicit stepper only");
  m.SyncSimbody();
  const SimTK::State& s = m.state;
  m.system.realize(s, SimTK::Stage::Position);
  TreeMatrix own;
  m.tree->MassMatrix(&own);
  Eigen::MatrixXd simbody;
  m.matter.calcM(s, m.M);
  Impl::CopyTo(m.M, &simbody);
  const double dm = (Eigen::MatrixXd(own) - simbody).cwiseAbs().maxCoeff();
  double dj = 0.0;
  for (const SphereDef& d : m.contact->spheres()) {
    const SimTK::Vec3 p = d.body.getBodyTransform(s) * d.centre_B;
    m.tree->PointJacobian(d.link, Eigen::Vector3d(p[0], p[1], p[2]), &m.Jp);
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(3, own.cols());
    for (int c = 0; c < m.tree->chain_size(d.link); ++c) full.col(m.tree->chain_column(d.link, c)) = m.Jp.col(c);
    SimTK::Array_<SimTK::MobilizedBodyIndex> body(1, d.body.getMobilizedBodyIndex());
    SimTK::Array_<SimTK::Vec3> station(1, d.centre_B);
    m.matter.calcStationJacobian(s, body, station, m.JS);
    Eigen::MatrixXd ref;
    Impl::CopyTo(m.JS, &ref);
    dj = std::max(dj, (full - ref).cwiseAbs().maxCoeff());
  }
  return {dm, dj};
}

DynamicsMismatch Multibody::OwnDynamicsMismatch() const {
  Impl& m = *impl_;
  if (!m.own_stepper()) throw std::logic_error("OwnDynamicsMismatch: semi_implicit stepper only");
  m.SyncSimbody();
  const SimTK::State& s = m.state;
  m.system.realize(s, SimTK::Stage::Dynamics);
  DynamicsMismatch out;
  // Generalized forces: Simbody's inverse dynamics at u̇ = 0 with its own force elements (the
  // same servo, contact, torso-load and gravity laws, reading the same inputs).
  m.matter.calcResidualForceIgnoringConstraints(s, m.system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                                m.system.getRigidBodyForces(s, SimTK::Stage::Dynamics),
                                                SimTK::Vector(), m.residual);
  m.OwnForces();
  for (int i = 0; i < m.tree->nu(); ++i) {
    out.generalized_force_scale = std::max(out.generalized_force_scale, std::abs(m.residual[i]));
    out.generalized_force = std::max(out.generalized_force, std::abs(m.b[i] + m.residual[i]));
  }
  SimTK::Vector u(m.tree->nu()), qdot;
  for (int i = 0; i < m.tree->nu(); ++i) u[i] = m.u_own[i];
  m.matter.multiplyByN(s, false, u, qdot);
  m.tree->Qdot(m.u_own, &m.qdot);
  for (int i = 0; i < m.tree->nq(); ++i) out.qdot = std::max(out.qdot, std::abs(m.qdot[i] - qdot[i]));
  for (std::size_t i = 0; i < m.link_mobods.size(); ++i) {
    const int b = static_cast<int>(i);
    const SimTK::Transform& X = m.link_mobods[i].getBodyTransform(s);
    const SimTK::SpatialVec& V = m.link_mobods[i].getBodyVelocity(s);
    out.pose = std::max(out.pose, (FromSim(X.p()) - m.tree->origin(b)).cwiseAbs().maxCoeff());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out.pose = std::max(out.pose, std::abs(X.R().asMat33()(r, c) - m.tree->R(b)(r, c)));
    out.velocity = std::max(out.velocity, (FromSim(V[0]) - m.tree->omega(b)).cwiseAbs().maxCoeff());
    out.velocity = std::max(out.velocity,
                            (FromSim(V[1]) - m.tree->PointVelocity(b, m.tree->origin(b))).cwiseAbs().maxCoeff());
  }
  out.com = (FromSim(m.matter.calcSystemMassCenterLocationInGround(s)) - m.tree->Com()).cwiseAbs().maxCoeff();
  out.com_velocity =
      (FromSim(m.matter.calcSystemMassCenterVelocityInGround(s)) - m.tree->ComVelocity()).cwiseAbs().maxCoeff();
  return out;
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
  const Impl& m = *impl_;
  JointVector out;
  for (int i = 0; i < kNumServos; ++i)
    out[i] = m.own_stepper() ? m.q_own[m.servo->q_index(i)]
                             : m.servo_mobods[static_cast<std::size_t>(i)].getOneQ(m.S(), SimTK::MobilizerQIndex(0));
  return out;
}
JointVector Multibody::qdot() const {
  const Impl& m = *impl_;
  JointVector out;
  for (int i = 0; i < kNumServos; ++i)
    out[i] = m.own_stepper() ? m.u_own[m.servo->u_index(i)]
                             : m.servo_mobods[static_cast<std::size_t>(i)].getOneU(m.S(), SimTK::MobilizerUIndex(0));
  return out;
}
Iso3 Multibody::TorsoPose() const { return LinkPose(0); }
Iso3 Multibody::LinkPose(int model_link) const {
  const Impl& m = *impl_;
  if (m.own_stepper()) {
    Iso3 X = Iso3::Identity();
    X.linear() = m.tree->R(model_link);
    X.translation() = m.tree->origin(model_link);
    return X;
  }
  return FromSim(m.link_mobods[static_cast<std::size_t>(model_link)].getBodyTransform(m.S()));
}
V3 Multibody::Com() const {
  const Impl& m = *impl_;
  if (m.own_stepper()) return m.tree->Com();
  return FromSim(m.matter.calcSystemMassCenterLocationInGround(m.S()));
}
V3 Multibody::ComVelocity() const {
  const Impl& m = *impl_;
  if (m.own_stepper()) return m.tree->ComVelocity();
  return FromSim(m.matter.calcSystemMassCenterVelocityInGround(m.S()));
}
double Multibody::TotalMass() const {
  const Impl& m = *impl_;
  if (m.own_stepper()) return m.tree->total_mass();
  return m.matter.calcSystemMass(m.S());
}

ImuIdeal Multibody::Imu() const {
  Impl& m = *impl_;
  if (m.own_stepper()) {
    // The acceleration of the next step from this state (computed once, reused by the step).
    m.Accelerations(m.step_s);
    const Eigen::Vector3d a_G = m.tree->BaseStationAcceleration(FromSim(m.imu_station_B), m.udot);
    const Eigen::Vector3d& w_G = m.tree->omega(0);
    const Eigen::Matrix3d& R_GB = m.tree->R(0);
    const Eigen::Vector3d g_G(0, 0, -m.gravity_mps2);
    const Eigen::Matrix3d R_GI = R_GB * m.R_B_imu_L;
    ImuIdeal out;
    out.gyro_radps = R_GI.transpose() * w_G;
    out.specific_force_mps2 = R_GI.transpose() * (a_G - g_G);
    return out;
  }
  const SimTK::State& s = m.S();
  m.system.realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vec3 a_S = m.base.findStationAccelerationInGround(s, m.imu_station_B);
  const SimTK::Rotation R_GI = m.base.getBodyRotation(s) * m.R_B_imu;
  const SimTK::Vec3 w_S = m.base.getBodyAngularVelocity(s);
  const SimTK::Vec3 g_S(0, 0, -m.gravity_mps2);
  ImuIdeal out;
  out.gyro_radps = FromSim(~R_GI * w_S);
  out.specific_force_mps2 = FromSim(~R_GI * (a_S - g_S));
  return out;
}

void Multibody::Contacts(std::vector<SphereContact>* out) const {
  const Impl& m = *impl_;
  out->clear();
  const auto& spheres = m.contact->spheres();
  if (m.own_stepper()) {
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      double pen = 0.0;
      Eigen::Vector3d p, v;
      if (!m.OwnSphere(i, &pen, &p, &v)) continue;
      SphereContact c;
      c.point_W = p;
      c.force_W = m.contact->Law(spheres[i].k, pen, v);
      c.foot = spheres[i].foot;
      out->push_back(c);
    }
    return;
  }
  const SimTK::State& s = m.S();
  m.system.realize(s, SimTK::Stage::Velocity);
  SimTK::Vec3 p(0), f(0);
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
