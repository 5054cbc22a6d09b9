#include "plants/gtx3_mujoco/mujoco_physics.h"

#include <mujoco/mujoco.h>

#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/error.h"
#include "plants/gtx3/servo_law.h"

namespace gaitproof::gtx3 {
namespace {

/// mj_loadXML and mj_saveLastXML share MuJoCo's global parser state: one model at a time.
std::mutex& ParserMutex() {
  static std::mutex m;
  return m;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the URDF for MuJoCo");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Inserts `what` after the first '>' at or after the first occurrence of `anchor`.
void InsertAfterTag(std::string* xml, const std::string& anchor, const std::string& what) {
  const std::size_t a = xml->find(anchor);
  const std::size_t end = a == std::string::npos ? a : xml->find('>', a);
  if (end == std::string::npos) throw std::logic_error("gtx3_mujoco MJCF: '" + anchor + "' not found");
  xml->insert(end + 1, what);
}

/// Compiles `xml` from memory (as file `name`); the caller holds ParserMutex.
mjModel* CompileFromMemory(const std::string& name, const std::string& xml, const std::string& origin) {
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo VFS: cannot add " + name);
  const int i = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(name.c_str(), vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw InputError(origin + ": MuJoCo cannot load it: " + err);
  return m;
}

/// MuJoCo's import of the URDF as MJCF text (the caller holds ParserMutex). The extension
/// element keeps the jointless root link (the torso) a body of its own: with the importer's
/// default fusestatic="true" it would be fused into the world.
std::string ImportUrdf(const std::string& urdf_path) {
  std::string urdf = ReadText(urdf_path);
  InsertAfterTag(&urdf, "<robot", "\n  <mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>");
  mjModel* imported = CompileFromMemory("gtx3.urdf", urdf, urdf_path);
  // mj_saveLastXML writes the last loaded model's MJCF to a file only.
  std::string tmp = (std::filesystem::temp_directory_path() / "gaitproof_gtx3_mjcf_XXXXXX").string();
  const int fd = mkstemp(tmp.data());
  if (fd < 0) {
    mj_deleteModel(imported);
    throw std::runtime_error("gtx3_mujoco: cannot create a temporary file");
  }
  close(fd);
  char err[1000] = "";
  const int saved = mj_saveLastXML(tmp.c_str(), imported, err, sizeof err);
  mj_deleteModel(imported);
  std::string xml = saved ? ReadText(tmp) : std::string();
  std::filesystem::remove(tmp);
  if (!saved) throw std::runtime_error(std::string("mj_saveLastXML: ") + err);
  return xml;
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The contact defaults (robot spheres) and the ground plane, with the mapped parameters.
std::string ContactAttributes(const MujocoContactMapping& c) {
  return "condim=\"3\" friction=\"" + Num(c.friction) + " 0.005 0.0001\" solref=\"" + Num(c.timeconst_s) + " " +
         Num(c.damping_ratio) + "\" solimp=\"" + Num(c.impedance) + " " + Num(c.impedance) + " 0.001 0.5 2\"";
}

}  // namespace

std::string MujocoVersion() {
  const int v = mj_version();  // 222 for 2.2.2
  return std::to_string(v / 100) + "." + std::to_string((v / 10) % 10) + "." + std::to_string(v % 10);
}

/// MuJoCo's contact impedance d, held constant over the penetration (solimp d0 = dwidth): its
/// default range's upper end.
constexpr double kImpedance = 0.95;
/// Sole spheres sharing the weight in single support (the four corners of one sole).
constexpr int kSoleSpheresLoaded = 4;

MujocoContactMapping MapContact(const Gtx3RobotSpec& spec, double robot_mass_kg, double sole_sphere_radius_m) {
  const ContactSpec& cs = spec.multibody.contact;
  MujocoContactMapping c;
  const double share_kg = robot_mass_kg / kSoleSpheresLoaded;
  c.sphere_load_N = share_kg * spec.gravity_mps2;
  const double k_hertz = (4.0 / 3.0) * cs.stiffness_Pa * std::sqrt(sole_sphere_radius_m);
  c.static_depth_m = std::pow(c.sphere_load_N / k_hertz, 2.0 / 3.0);
  // F = k·x^1.5·(1 + 1.5·c·ẋ): ∂F/∂x = 1.5·k·x^0.5, ∂F/∂ẋ = 1.5·c·F at the static point.
  c.stiffness_N_per_m = 1.5 * k_hertz * std::sqrt(c.static_depth_m);
  c.damping_Ns_per_m = 1.5 * cs.dissipation_s_per_m * c.sphere_load_N;
  c.natural_frequency_radps = std::sqrt(c.stiffness_N_per_m / share_kg);
  c.damping_ratio = c.damping_Ns_per_m / (2.0 * std::sqrt(c.stiffness_N_per_m * share_kg));
  // MuJoCo's reference r̈ + (2/τ)·ṙ + r/(τ·ζ)² = (1 − d)·a0 (solimp d constant): the same
  // frequency and damping ratio for τ = 1/(ζ·ω).
  c.timeconst_s = 1.0 / (c.damping_ratio * c.natural_frequency_radps);
  c.impedance = kImpedance;
  c.mujoco_static_depth_m = (1.0 - c.impedance) * spec.gravity_mps2 / (c.natural_frequency_radps * c.natural_frequency_radps);
  c.friction = cs.static_friction;
  return c;
}

std::string MujocoModelXml(const Gtx3RobotSpec& spec, const Kinematics& kin, const std::string& urdf_path) {
  const MultibodySpec& mb = spec.multibody;
  const RobotModel& model = kin.model();
  double sole_radius = 0.0;
  for (const ContactSphere& s : model.links[static_cast<std::size_t>(kin.foot_link(Side::kRight))].spheres)
    sole_radius = std::max(sole_radius, s.radius_m);
  if (!(sole_radius > 0.0)) throw InputError(urdf_path + ": the right foot has no contact sphere");
  const MujocoContactMapping contact = MapContact(spec, model.TotalMass(), sole_radius);

  std::string xml = ImportUrdf(urdf_path);
  // Empty bodies (<body .../>: no mass, no geometry, no joint; the fixed imu_link) have no
  // effect on the dynamics; removing them is what the plant's URDF loader does when it merges
  // fixed links (MuJoCo 2.2.2 does not fuse static bodies in a model with actuators).
  xml = std::regex_replace(xml, std::regex("\\n *<body [^>]*/>"), "");
  InsertAfterTag(&xml, "<mujoco",
                 "\n  <option timestep=\"" + Num(mb.integrator.step_s) + "\" integrator=\"Euler\" cone=\"elliptic\"" +
                     " gravity=\"0 0 " + Num(-spec.gravity_mps2) + "\"><flag limit=\"disable\"/></option>");
  const std::size_t def = xml.find("<default/>");
  if (def == std::string::npos) throw std::logic_error("gtx3_mujoco MJCF: expected an empty <default/>");
  xml.replace(def, std::strlen("<default/>"),
              "<default><joint armature=\"" + Num(mb.servo.armature_kgm2) +
                  "\" damping=\"0\" frictionloss=\"0\"/><geom contype=\"1\" conaffinity=\"0\" " +
                  ContactAttributes(contact) + "/></default>");
  InsertAfterTag(&xml, "<worldbody",
                 "\n    <geom name=\"gaitproof_floor\" type=\"plane\" size=\"10 10 0.1\" contype=\"0\" conaffinity=\"1\" " +
                     ContactAttributes(contact) + "/>");
  const ModelFrame& imu = model.Frame(mb.names.imu_link);
  if (imu.link != 0) throw InputError("multibody.names.imu_link must be fixed on the torso");
  const Eigen::Quaterniond q_imu(imu.X_LF.linear());
  const V3 p_imu = imu.X_LF.translation();
  InsertAfterTag(&xml, "<body name=\"" + mb.names.torso_link + "\"",
                 "\n      <freejoint name=\"gaitproof_base\"/>\n      <site name=\"gaitproof_imu\" pos=\"" + Num(p_imu.x()) +
                     " " + Num(p_imu.y()) + " " + Num(p_imu.z()) + "\" quat=\"" + Num(q_imu.w()) + " " + Num(q_imu.x()) +
                     " " + Num(q_imu.y()) + " " + Num(q_imu.z()) + "\"/>");
  std::vector<std::string> joints = mb.names.right_leg_joints;
  joints.insert(joints.end(), mb.names.left_leg_joints.begin(), mb.names.left_leg_joints.end());
  std::string tail = "  <actuator>\n";
  for (const std::string& j : joints) tail += "    <motor name=\"" + j + "\" joint=\"" + j + "\" gear=\"1\"/>\n";
  tail += "  </actuator>\n  <sensor>\n    <gyro name=\"gaitproof_gyro\" site=\"gaitproof_imu\"/>\n"
          "    <accelerometer name=\"gaitproof_accel\" site=\"gaitproof_imu\"/>\n  </sensor>\n";
  const std::size_t end = xml.rfind("</mujoco>");
  if (end == std::string::npos) throw std::logic_error("gtx3_mujoco MJCF: no </mujoco>");
  xml.insert(end, tail);
  return xml;
}

namespace {

/// What the outputs need of MuJoCo's derived quantities (positions, velocities, forces).
enum class Derived { kStale, kInputsChanged, kValid };

class MujocoPhysics final : public Physics {
 public:
  MujocoPhysics(const Kinematics& kin, const Gtx3RobotSpec& spec, const std::string& urdf_path)
      : servo_(spec.multibody.servo), step_s_(spec.multibody.integrator.step_s), gravity_(spec.gravity_mps2) {
    {
      std::lock_guard<std::mutex> lock(ParserMutex());
      m_ = CompileFromMemory("gtx3_mujoco.xml", MujocoModelXml(spec, kin, urdf_path), urdf_path);
    }
    d_ = mj_makeData(m_);
    Index(kin, spec);
    target_.setZero();
    scale_.setOnes();
  }
  ~MujocoPhysics() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoPhysics(const MujocoPhysics&) = delete;
  MujocoPhysics& operator=(const MujocoPhysics&) = delete;

  void SetState(double t_s, const Iso3& X_WT, const V3& omega_W, const V3& v_W, const JointVector& q,
                const JointVector& qdot) override {
    mj_resetData(m_, d_);
    const Eigen::Quaterniond quat(X_WT.linear());
    for (int k = 0; k < 3; ++k) d_->qpos[root_q_ + k] = X_WT.translation()[k];
    d_->qpos[root_q_ + 3] = quat.w();
    d_->qpos[root_q_ + 4] = quat.x();
    d_->qpos[root_q_ + 5] = quat.y();
    d_->qpos[root_q_ + 6] = quat.z();
    // The free joint's velocity: the body origin's in {W}, the angular one in the body frame.
    const V3 omega_B = X_WT.linear().transpose() * omega_W;
    for (int k = 0; k < 3; ++k) {
      d_->qvel[root_d_ + k] = v_W[k];
      d_->qvel[root_d_ + 3 + k] = omega_B[k];
    }
    for (int i = 0; i < kNumServos; ++i) {
      d_->qpos[qadr_[Us(i)]] = q[i];
      d_->qvel[dadr_[Us(i)]] = qdot[i];
    }
    d_->time = t_s;
    t_ = t_s;
    target_ = q;
    scale_.setOnes();
    push_W_.setZero();
    dm_ = 0.0;
    dm_at_T_.setZero();
    com_shift_T_.setZero();
    SetFrictionScale(1.0);
    counters_ = PlantCounters{};
    derived_ = Derived::kStale;
  }

  SolverStatus StepTo(double report_s, double /*hard_s*/) override {
    // Fixed steps to exactly report_s; a remainder under 5 % of a step is merged into the last
    // one (as the semi-implicit stepper does): nothing to interpolate.
    while (t_ < report_s - 1e-12) {
      double h = report_s - t_;
      if (h > 1.05 * step_s_) h = step_s_;
      Forward();
      m_->opt.timestep = h;
      mj_Euler(m_, d_);
      m_->opt.timestep = step_s_;
      t_ += h;
      derived_ = Derived::kStale;
      ++counters_.integrator_steps;
      for (int i = 0; i < m_->nq; ++i)
        if (!std::isfinite(d_->qpos[i])) return SolverStatus::kNonFinite;
      for (int i = 0; i < m_->nv; ++i)
        if (!std::isfinite(d_->qvel[i])) return SolverStatus::kNonFinite;
    }
    return SolverStatus::kOk;
  }
  double time_s() const override { return t_; }

  void SetServoTargets(const JointVector& q_cmd) override {
    target_ = q_cmd;
    InputsChanged();
    ++counters_.reinitialisations;
  }
  void SetServoTorqueScale(const JointVector& scale) override {
    scale_ = scale;
    InputsChanged();
  }
  void SetPushForce(const V3& force_W) override {
    push_W_ = force_W;
    InputsChanged();
  }
  void SetModelError(double dm_kg, const V3& at_T, const V3& com_shift_T) override {
    dm_ = dm_kg;
    dm_at_T_ = at_T;
    com_shift_T_ = com_shift_T;
    InputsChanged();
  }
  void SetFrictionScale(double scale) override {
    // MuJoCo copies the friction into each contact when it detects it: a change needs the
    // position stage again.
    for (int g = 0; g < m_->ngeom; ++g) m_->geom_friction[3 * g] = scale * friction_[static_cast<std::size_t>(g)];
    derived_ = Derived::kStale;
  }

  JointVector q() const override {
    JointVector out;
    for (int i = 0; i < kNumServos; ++i) out[i] = d_->qpos[qadr_[Us(i)]];
    return out;
  }
  JointVector qdot() const override {
    JointVector out;
    for (int i = 0; i < kNumServos; ++i) out[i] = d_->qvel[dadr_[Us(i)]];
    return out;
  }
  Iso3 TorsoPose() const override {
    Iso3 X = Iso3::Identity();
    const mjtNum* p = d_->qpos + root_q_;
    X.linear() = Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
    X.translation() = V3(p[0], p[1], p[2]);
    return X;
  }
  Iso3 LinkPose(int model_link) const override {
    Forward();
    const int b = link_body_[static_cast<std::size_t>(model_link)];
    Iso3 X = Iso3::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) X.linear()(r, c) = d_->xmat[9 * b + 3 * r + c];
    X.translation() = V3(d_->xpos[3 * b], d_->xpos[3 * b + 1], d_->xpos[3 * b + 2]);
    return X;
  }
  V3 Com() const override {
    Forward();
    return V3(d_->subtree_com[0], d_->subtree_com[1], d_->subtree_com[2]);
  }
  V3 ComVelocity() const override {
    Forward();
    mj_subtreeVel(m_, d_);
    return V3(d_->subtree_linvel[0], d_->subtree_linvel[1], d_->subtree_linvel[2]);
  }
  double TotalMass() const override { return mj_getTotalmass(m_); }

  ImuIdeal Imu() const override {
    Forward();
    ImuIdeal out;
    for (int k = 0; k < 3; ++k) {
      out.gyro_radps[k] = d_->sensordata[gyro_adr_ + k];
      out.specific_force_mps2[k] = d_->sensordata[accel_adr_ + k];
    }
    return out;
  }

  void Contacts(std::vector<SphereContact>* out) const override {
    Forward();
    out->clear();
    mjtNum f_c[6];
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      // The contact normal points from geom1 to geom2; the force is the one on geom2.
      const bool robot_second = c.geom1 == floor_geom_;
      const int robot_geom = robot_second ? c.geom2 : c.geom1;
      mj_contactForce(m_, d_, i, f_c);
      V3 f = V3::Zero();
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) f[k] += c.frame[3 * r + k] * f_c[r];
      SphereContact s;
      s.force_W = robot_second ? f : V3(-f);
      s.point_W = V3(c.pos[0], c.pos[1], 0.0);
      s.foot = geom_foot_[static_cast<std::size_t>(robot_geom)];
      out->push_back(s);
    }
  }
  PlantCounters counters() const override { return counters_; }

 private:
  static std::size_t Us(int i) { return static_cast<std::size_t>(i); }

  void Index(const Kinematics& kin, const Gtx3RobotSpec& spec) {
    const MultibodyNames& names = spec.multibody.names;
    std::vector<std::string> joints = names.right_leg_joints;
    joints.insert(joints.end(), names.left_leg_joints.begin(), names.left_leg_joints.end());
    if (joints.size() != static_cast<std::size_t>(kNumServos) || m_->nu != kNumServos)
      throw std::logic_error("gtx3_mujoco: expected 12 servos");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, joints[i].c_str());
      if (j < 0) throw InputError("gtx3_mujoco: the MuJoCo model has no joint " + joints[i]);
      qadr_[i] = m_->jnt_qposadr[j];
      dadr_[i] = m_->jnt_dofadr[j];
    }
    torso_ = mj_name2id(m_, mjOBJ_BODY, names.torso_link.c_str());
    if (torso_ < 0) throw InputError("gtx3_mujoco: the MuJoCo model has no body " + names.torso_link);
    root_q_ = m_->jnt_qposadr[m_->body_jntadr[torso_]];
    root_d_ = m_->jnt_dofadr[m_->body_jntadr[torso_]];
    const RobotModel& model = kin.model();
    for (const ModelLink& L : model.links) {
      const int b = mj_name2id(m_, mjOBJ_BODY, L.name.c_str());
      if (b < 0) throw InputError("gtx3_mujoco: the MuJoCo model has no body " + L.name);
      link_body_.push_back(b);
    }
    floor_geom_ = mj_name2id(m_, mjOBJ_GEOM, "gaitproof_floor");
    // Each geom's foot: the model link of the body it is welded to (fixed URDF links are bodies
    // of their own in MuJoCo, merged links in the plant's model).
    geom_foot_.assign(static_cast<std::size_t>(m_->ngeom), -1);
    for (int g = 0; g < m_->ngeom; ++g) {
      friction_.push_back(m_->geom_friction[3 * g]);
      const int weld = m_->body_weldid[m_->geom_bodyid[g]];
      for (Side s : {Side::kRight, Side::kLeft})
        if (weld == link_body_[static_cast<std::size_t>(kin.foot_link(s))]) geom_foot_[static_cast<std::size_t>(g)] = FootIndex(s);
    }
    const int gyro = mj_name2id(m_, mjOBJ_SENSOR, "gaitproof_gyro");
    const int accel = mj_name2id(m_, mjOBJ_SENSOR, "gaitproof_accel");
    gyro_adr_ = m_->sensor_adr[gyro];
    accel_adr_ = m_->sensor_adr[accel];
    torso_ipos_ = V3(m_->body_ipos[3 * torso_], m_->body_ipos[3 * torso_ + 1], m_->body_ipos[3 * torso_ + 2]);
    torso_mass_ = m_->body_mass[torso_];
  }

  void InputsChanged() {
    if (derived_ == Derived::kValid) derived_ = Derived::kInputsChanged;
  }

  /// The servo torques and the torso loads of the current state and inputs.
  void ApplyLoads() const {
    for (int i = 0; i < kNumServos; ++i)
      d_->ctrl[i] = ServoTorque(servo_, target_[i], scale_[i], d_->qpos[qadr_[Us(i)]], d_->qvel[dadr_[Us(i)]], nullptr,
                                nullptr);
    // xfrc_applied acts at the body's COM: a force f at point p adds the torque (p − c) × f.
    const Iso3 X = TorsoPose();
    const V3 com = X * torso_ipos_;
    V3 force = push_W_, torque = V3::Zero();
    if (dm_ != 0.0) {
      const V3 w(0.0, 0.0, -dm_ * gravity_);
      force += w;
      torque += (X * dm_at_T_ - com).cross(w);
    }
    if (com_shift_T_.norm() > 0.0) torque += (X.linear() * com_shift_T_).cross(V3(0.0, 0.0, -torso_mass_ * gravity_));
    for (int k = 0; k < 3; ++k) {
      d_->xfrc_applied[6 * torso_ + k] = force[k];
      d_->xfrc_applied[6 * torso_ + 3 + k] = torque[k];
    }
  }

  /// MuJoCo's derived quantities for the current state and inputs (the next step reuses them).
  void Forward() const {
    if (derived_ == Derived::kValid) return;
    ApplyLoads();
    if (derived_ == Derived::kStale) {
      mj_forward(m_, d_);
    } else {
      mj_forwardSkip(m_, d_, mjSTAGE_VEL, 0);  // positions and velocities are unchanged
    }
    derived_ = Derived::kValid;
    ++counters_.rhs_evaluations;
  }

  ServoSpec servo_;
  double step_s_;
  double gravity_;
  mjModel* m_{nullptr};
  mjData* d_{nullptr};
  int torso_{-1};
  int root_q_{0}, root_d_{0};
  int floor_geom_{-1};
  int gyro_adr_{0}, accel_adr_{0};
  V3 torso_ipos_{V3::Zero()};
  double torso_mass_{0.0};
  std::array<int, kNumServos> qadr_{}, dadr_{};
  std::vector<int> link_body_;
  std::vector<int> geom_foot_;
  std::vector<double> friction_;

  double t_{0.0};
  JointVector target_;
  JointVector scale_;
  V3 push_W_{V3::Zero()};
  double dm_{0.0};
  V3 dm_at_T_{V3::Zero()};
  V3 com_shift_T_{V3::Zero()};
  mutable Derived derived_{Derived::kStale};
  mutable PlantCounters counters_;
};

}  // namespace

std::unique_ptr<Physics> MakeMujocoPhysics(const Kinematics& kin, const Gtx3RobotSpec& spec,
                                           const std::string& urdf_path) {
  return std::make_unique<MujocoPhysics>(kin, spec, urdf_path);
}

std::unique_ptr<Plant> MakeGtx3MujocoPlant(const Gtx3RobotSpec& spec, const std::string& repo_root) {
  return MakeGtx3PlantOn(spec, repo_root, "gtx3_mujoco", MakeMujocoPhysics);
}

}  // namespace gaitproof::gtx3
