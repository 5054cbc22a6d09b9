#include "plants/gtx3/multibody.h"

#include <Simbody.h>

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

/// Position servos (gtx3-software.md 4.1). Targets are inputs held between restarts.
class ServoForce : public SimTK::Force::Custom::Implementation {
 public:
  ServoForce(std::vector<SimTK::MobilizedBody> joints, const ServoSpec& spec)
      : joints_(std::move(joints)), spec_(spec) {
    target_.setZero();
    scale_.setOnes();
  }
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const double half_backlash = 0.5 * spec_.backlash_rad;
    for (int i = 0; i < kNumServos; ++i) {
      const SimTK::MobilizedBody& mb = joints_[static_cast<std::size_t>(i)];
      const double q = mb.getOneQ(s, SimTK::MobilizerQIndex(0));
      const double u = mb.getOneU(s, SimTK::MobilizerUIndex(0));
      double e = target_[i] - q;
      if (half_backlash > 0.0) e -= half_backlash * std::tanh(e / half_backlash);
      double tau = spec_.kp_Nm_per_rad * e - spec_.kd_Nms_per_rad * u -
                   spec_.coulomb_friction_Nm * std::tanh(u / spec_.coulomb_velocity_radps);
      const double sign = tau >= 0.0 ? 1.0 : -1.0;
      const double tau_max =
          scale_[i] * spec_.stall_torque_Nm * std::clamp(1.0 - sign * u / spec_.no_load_speed_radps, 0.0, 1.0);
      tau = std::clamp(tau, -tau_max, tau_max);
      mb.applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), tau, mobility_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  JointVector target_;
  JointVector scale_;

 private:
  std::vector<SimTK::MobilizedBody> joints_;
  ServoSpec spec_;
};

struct SphereDef {
  SimTK::MobilizedBody body;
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

  /// Force of the ground on sphere i, and its application point in {W}. False: no contact.
  bool SphereForce(const SimTK::State& s, std::size_t i, SimTK::Vec3* point_G, SimTK::Vec3* force_G) const {
    const SphereDef& d = spheres_[i];
    const SimTK::Vec3 c = d.body.findStationLocationInGround(s, d.centre_B);
    const double pen = d.radius - c[2];
    if (pen <= 0.0) return false;
    const SimTK::Vec3 p(c[0], c[1], 0.0);
    const SimTK::Vec3 v = d.body.findStationVelocityInGround(s, d.body.findStationAtGroundPoint(s, p));
    const double pen_rate = -v[2];
    const double fn = std::max(0.0, d.k * std::pow(pen, 1.5) * (1.0 + 1.5 * spec_.dissipation_s_per_m * pen_rate));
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
    *point_G = p;
    *force_G = f;
    return true;
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    SimTK::Vec3 p(0), f(0);
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      if (!SphereForce(s, i, &p, &f)) continue;
      const SphereDef& d = spheres_[i];
      d.body.applyForceToBodyPoint(s, d.body.findStationAtGroundPoint(s, p), f, body_forces);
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
  std::unique_ptr<SimTK::Integrator> integ;
  SimTK::Vec3 imu_station_B{0, 0, 0};
  SimTK::Rotation R_B_imu;
  double gear_ratio{1.0};
  double total_mass{0.0};
  bool has_rotors{false};
  double gravity_mps2{0.0};

  void Restart() {
    integ->reinitialize(SimTK::Stage::Dynamics, false);
  }
  const SimTK::State& S() const { return integ->getState(); }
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
  const IntegratorSpec& is = spec.integrator;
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
  // Realization counts survive initialize(): without the reset an episode's counters would
  // depend on the episodes the same plant ran before it.
  m.integ->resetAllStatistics();
  m.integ->initialize(m.state);
  counters_ = PlantCounters{};
}

SolverStatus Multibody::StepTo(double report_s, double hard_s) {
  const double t_s = report_s;
  Impl& m = *impl_;
  try {
    int guard = 0;
    constexpr int kMaxCalls = 100000;
    while (m.integ->getTime() < t_s - 1e-12) {
      m.integ->stepTo(t_s, hard_s);
      if (m.integ->isSimulationOver() || ++guard > kMaxCalls) return SolverStatus::kFailure;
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
  counters_.integrator_steps = m.integ->getNumStepsTaken();
  counters_.rhs_evaluations = m.integ->getNumRealizations();
  return SolverStatus::kOk;
}

double Multibody::time_s() const { return impl_->integ->getTime(); }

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
  const Impl& m = *impl_;
  const SimTK::State& s = m.S();
  m.system.realize(s, SimTK::Stage::Acceleration);
  const SimTK::Rotation R_GI = m.base.getBodyRotation(s) * m.R_B_imu;
  const SimTK::Vec3 w_G = m.base.getBodyAngularVelocity(s);
  const SimTK::Vec3 a_G = m.base.findStationAccelerationInGround(s, m.imu_station_B);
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
