// Real-time factor of the GTX-III plant: a 20 s walking episode with pushes, with the
// unchanged controller, on one core. Counter "rtf" = simulated seconds per wall second.
// Variants: the robot spec as shipped (semi-implicit stepper, joint-space armature) and the
// Simbody CPodes configurations it replaced (no armature; geared-rotor armature, the reference).
// Needs gaitproof_plant_gtx3 and gaitproof_control linked (see tests/bench/CMakeLists.txt).
//
// With MuJoCo (GAITPROOF_HAVE_MUJOCO, Debian libmujoco-dev) the same workload also runs in a
// MuJoCo peer built from the same URDF (BM_Gtx3MujocoPeer, below), and the peer reports the
// ratio of this plant's real-time factor to its own.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstdint>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/random.h"
#include "core/robot_spec.h"
#include "plants/gtx3/gtx3_plant.h"

#ifdef GAITPROOF_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <Eigen/Geometry>

#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/robot_model.h"
#include "plants/gtx3/servo_law.h"
#include "plants/gtx3_mujoco/mujoco_physics.h"
#endif

namespace {

constexpr double kEpisode_s = 20.0;
constexpr double kFirstPush_s = 1.6;      // one push per gait cycle from here
constexpr double kPushDuration_s = 0.05;
constexpr double kPushAmplitude_N = 10.0;

/// Real-time factor of BM_Gtx3WalkWithPushes/spec when it ran earlier in this process (Google
/// Benchmark runs the cases in registration order); 0 otherwise.
double g_spec_rtf = 0.0;
double g_spec_rtf_cpu = 0.0;  ///< the same, per second of CPU time

/// Resets `plant` and `ctrl` to the start of benchmark episode `episode`: the nominal start,
/// one random push per gait cycle (appended to `pushes` if given). Returns the first feedback.
gaitproof::Feedback StartEpisode(const gaitproof::Gtx3RobotSpec& spec, gaitproof::Plant* plant,
                                 gaitproof::Controller* ctrl, const gaitproof::VelocityCommand& v,
                                 std::uint64_t episode, std::vector<gaitproof::Push>* pushes) {
  using namespace gaitproof;
  RandomStream rng(2025, episode, "bench/gtx3");
  plant->Reset(ctrl->NominalStart(v), rng.Derive("plant"));
  RandomStream push_rng = rng.Derive("push");
  for (double t = kFirstPush_s; t < kEpisode_s; t += 2.0 * spec.gait.step_time_s) {
    Push p;
    p.t_start_s = t;
    p.duration_s = kPushDuration_s;
    p.force_W = Vec3(push_rng.Uniform(-kPushAmplitude_N, kPushAmplitude_N),
                     push_rng.Uniform(-kPushAmplitude_N, kPushAmplitude_N),
                     push_rng.Uniform(-kPushAmplitude_N, kPushAmplitude_N));
    plant->AddPush(p);
    if (pushes != nullptr) pushes->push_back(p);
  }
  Feedback fb = plant->GetFeedback();
  ctrl->Reset(fb, v);
  return fb;
}

/// CPU time this thread has used [s].
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

gaitproof::VelocityCommand WalkCommand() {
  gaitproof::VelocityCommand v;
  v.vx_mps = 0.0625;
  return v;
}

gaitproof::Gtx3RobotSpec LoadSpec() {
  return gaitproof::LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
}

/// The closed-loop walk with pushes on `plant`; returns the real-time factor.
double RunWalkWithPushes(benchmark::State& state, const gaitproof::Gtx3RobotSpec& spec, gaitproof::Plant* plant) {
  using namespace gaitproof;
  ControllerOptions opt;
  auto ctrl = MakeController(opt, spec);
  const VelocityCommand v = WalkCommand();
  double simulated = 0.0, wall = 0.0, cpu = 0.0;
  std::uint64_t episode = 0;
  for (auto _ : state) {
    Feedback fb = StartEpisode(spec, plant, ctrl.get(), v, episode++, nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpuSeconds();
    const int n = static_cast<int>(kEpisode_s / opt.period_s);
    for (int k = 0; k < n; ++k) {
      plant->Advance(ctrl->Update(fb, v), opt.period_s);
      fb = plant->GetFeedback();
    }
    cpu += ThreadCpuSeconds() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += kEpisode_s;
    benchmark::DoNotOptimize(fb);
  }
  state.counters["rtf"] = simulated / wall;
  // Per second of this thread's CPU time: the real-time factor per core even on a shared machine.
  state.counters["rtf_cpu"] = simulated / cpu;
  state.counters["steps_per_s"] = static_cast<double>(plant->Counters().integrator_steps) / kEpisode_s;
  state.counters["fell"] = plant->GetTruth().tilt_rad > 0.785 ? 1.0 : 0.0;
  return simulated / wall;
}

void BM_Gtx3WalkWithPushes(benchmark::State& state, const char* method, const char* armature) {
  using namespace gaitproof;
  Gtx3RobotSpec spec = LoadSpec();
  if (method != nullptr) spec.multibody.integrator.method = method;
  if (armature != nullptr) spec.multibody.servo.armature_model = armature;
  auto plant = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  const double rtf = RunWalkWithPushes(state, spec, plant.get());
  if (method == nullptr && armature == nullptr) g_spec_rtf = rtf;
  if (method == nullptr && armature == nullptr) g_spec_rtf_cpu = state.counters["rtf_cpu"];
}
BENCHMARK_CAPTURE(BM_Gtx3WalkWithPushes, spec, nullptr, nullptr)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Gtx3WalkWithPushes, cpodes_none, "cpodes", "none")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Gtx3WalkWithPushes, cpodes_geared_rotor, "cpodes", "geared_rotor")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

#ifdef GAITPROOF_HAVE_MUJOCO
// The same closed-loop workload on plant gtx3_mujoco: the robot software over MuJoCo's
// dynamics and contact (plants/gtx3_mujoco/mujoco_physics.h).
void BM_Gtx3MujocoPlantWalkWithPushes(benchmark::State& state) {
  const gaitproof::Gtx3RobotSpec spec = LoadSpec();
  auto plant = gaitproof::gtx3::MakeGtx3MujocoPlant(spec, GAITPROOF_SOURCE_DIR);
  const double rtf = RunWalkWithPushes(state, spec, plant.get());
  if (g_spec_rtf > 0.0) state.counters["ratio_spec_over_mujoco_plant"] = g_spec_rtf / rtf;
  if (g_spec_rtf_cpu > 0.0)
    state.counters["ratio_spec_over_mujoco_plant_cpu"] = g_spec_rtf_cpu / state.counters["rtf_cpu"];
}
BENCHMARK(BM_Gtx3MujocoPlantWalkWithPushes)->Unit(benchmark::kMillisecond)->Iterations(3);
#endif

#ifdef GAITPROOF_HAVE_MUJOCO
// ---------------------------------------------------------------------------------------------
// MuJoCo peer: the same robot and the same 20 s workload in MuJoCo (2.2.2, Debian), to put the
// plant's speed in context. Built only when MuJoCo is found (tests/bench/CMakeLists.txt).
//
// Workload. Episode 0 of BM_Gtx3WalkWithPushes is run once, untimed, on the plant with the spec
// as shipped; every 8 ms tick records the joint command the pattern generator issued. The
// servos receive a command after the bus latency (servo.latency_s), so the targets the Simbody
// model held at any time follow from the issued commands; the pushes are the episode's own.
// MuJoCo then replays those targets and pushes open loop from the plant's initial state: at
// each 1 ms step the targets and the push are those the plant held at the middle of the step
// (the 8.5 ms latency puts the target changes half-way between 1 ms steps). Open loop, the
// replay has no controller to catch it, so it could fall where the plant (closed loop) walks;
// counters torso_z_end_m, ncon_mean and torso_dev_1s_mm / torso_dev_end_mm (the largest torso
// distance from the plant's over the first second, and the distance at 20 s) show whether the
// workloads stayed comparable (measured: it walks, plants/gtx3/README.md). The standing variant
// (PD servos holding the initial pose, a 5 N forward push at the walk's push times) stays up
// regardless.
//
// Model. MuJoCo's own URDF importer reads plants/gtx3/gtx3.urdf, with one MuJoCo extension
// element added to the text in memory (<mujoco><compiler fusestatic="false"/></mujoco>): with
// the importer's default fusestatic="true" the jointless root link, the torso (2.83 kg), is
// fused into the world body. The import is saved as MJCF (mj_saveLastXML) and completed in
// code:
//   * a free joint on the torso (the plant's free-floating base);
//   * empty bodies removed: the fixed imu_link has no mass and no geometry, so removing it is
//     what the plant's URDF loader does when it merges fixed links (MuJoCo 2.2.2 does not fuse
//     static bodies in a model with actuators, so fusestatic cannot do it). Both models then
//     have 13 moving bodies and 6 + 12 degrees of freedom, 4.8 kg (counters bodies, dof,
//     mass_kg and the plant's ours_bodies, ours_mass_kg);
//   * a ground plane at z = 0, gravity -z of spec gravity_mps2, timestep integrator.step_s
//     (1 ms), integrator Euler (semi-implicit, as the plant's stepper);
//   * the reflected rotor inertia as MuJoCo joint armature (servo.armature_kgm2): the same
//     model as the plant's joint_space armature;
//   * one motor per servo; its torque is the plant's servo law (multibody_spec.h ServoSpec:
//     PD on the backlash dead band, Coulomb friction, torque-speed saturation), evaluated from
//     the state at the start of each step (explicit; the armature keeps the servo poles far
//     below 1/h);
//   * joint limits disabled (the plant has no joint stops);
//   * contact: the URDF collision spheres as the importer makes them (every sphere of the
//     plant: sole corners, knees, torso corners, elbows, head) against the plane only
//     (contype 1 / conaffinity 0 on the robot, the reverse on the plane: no self-collision,
//     as in the plant), condim 3, friction contact.static_friction. MuJoCo's contact is its own
//     soft-constraint model with default solref/solimp, not the plant's Hertz/Hunt-Crossley
//     law: the comparison is of cost at equal model size and step, not of contact physics.
// Setting GAITPROOF_MUJOCO_MJCF=<file> writes the final MJCF there for inspection.

constexpr double kStandingPush_N = 5.0;

struct Gtx3Recording {
  double latency_s{0.0};
  std::vector<double> t_issue_s;                 ///< tick start times
  std::vector<std::array<double, 12>> command;   ///< issued command per tick
  std::vector<gaitproof::Push> pushes;
  std::array<double, 12> q0{}, qdot0{};
  gaitproof::Vec3 torso_p0{gaitproof::Vec3::Zero()};
  Eigen::Matrix3d torso_R0{Eigen::Matrix3d::Identity()};
  gaitproof::Vec3 com_vel0{gaitproof::Vec3::Zero()};
  std::vector<gaitproof::Vec3> torso_p_end_tick;  ///< plant torso position at each tick end
  double wall_s{0.0};                             ///< the recorded run's wall time (with recording)
  double torso_z_end_m{0.0};
  int target_mismatches{0};  ///< ticks where the reconstructed targets or push differ from the plant's
  bool ok{false};
  int model_bodies{0};
  double model_mass_kg{0.0};

  /// Servo targets at time t: the newest command issued at or before t - latency (the
  /// plant's initial pose before the first arrives). `k` caches the search for increasing t.
  const std::array<double, 12>& TargetAt(double t, std::size_t* k) const {
    constexpr double kEps = 1e-9;
    while (*k < t_issue_s.size() && t_issue_s[*k] + latency_s <= t + kEps) ++*k;
    return *k == 0 ? q0 : command[*k - 1];
  }
  gaitproof::Vec3 PushAt(double t) const {
    constexpr double kEps = 1e-9;
    gaitproof::Vec3 f = gaitproof::Vec3::Zero();
    for (const gaitproof::Push& p : pushes)
      if (t >= p.t_start_s - kEps && t < p.t_start_s + p.duration_s - kEps) f += p.force_W;
    return f;
  }
};

/// Runs episode 0 of the spec plant once and records what the Simbody model received.
Gtx3Recording RecordSpecEpisode() {
  using namespace gaitproof;
  const Gtx3RobotSpec spec = LoadSpec();
  auto plant = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  ControllerOptions opt;
  auto ctrl = MakeController(opt, spec);
  const VelocityCommand v = WalkCommand();
  Gtx3Recording rec;
  rec.latency_s = spec.multibody.servo.latency_s;
  const gtx3::RobotModel model =
      gtx3::LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf);
  rec.model_bodies = static_cast<int>(model.links.size());
  rec.model_mass_kg = model.TotalMass();
  Feedback fb = StartEpisode(spec, plant.get(), ctrl.get(), v, 0, &rec.pushes);
  Gtx3Internals in;
  ReadGtx3Internals(*plant, &in);
  rec.q0 = in.joint_q;
  rec.qdot0 = in.joint_qdot;
  rec.torso_p0 = in.torso_position_W;
  rec.torso_R0 = in.torso_rotation_W;
  rec.com_vel0 = plant->GetTruth().com_vel_W;
  const int n = static_cast<int>(kEpisode_s / opt.period_s);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    const double t_start = plant->GetTruth().t_s;
    plant->Advance(ctrl->Update(fb, v), opt.period_s);
    fb = plant->GetFeedback();
    ReadGtx3Internals(*plant, &in);
    rec.t_issue_s.push_back(t_start);
    rec.command.push_back(in.servo_command);
    rec.torso_p_end_tick.push_back(in.torso_position_W);
    // The reconstruction must give the targets and push the plant holds at the end of the tick.
    std::size_t cursor = 0;
    const double t_check = plant->GetTruth().t_s - 1e-6;
    if (rec.TargetAt(t_check, &cursor) != in.servo_target || rec.PushAt(t_check) != in.push_W)
      ++rec.target_mismatches;
  }
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.ok = plant->GetTruth().solver == SolverStatus::kOk;
  rec.torso_z_end_m = in.torso_position_W.z();
  return rec;
}

const Gtx3Recording& Recording() {
  static const Gtx3Recording rec = RecordSpecEpisode();
  return rec;
}

class MujocoPeer {
 public:
  explicit MujocoPeer(const gaitproof::Gtx3RobotSpec& spec) : servo_(spec.multibody.servo) {
    const gaitproof::MultibodySpec& mb = spec.multibody;
    const std::string urdf_path = std::string(GAITPROOF_SOURCE_DIR) + "/" + mb.urdf;
    const gaitproof::gtx3::Kinematics kin(gaitproof::gtx3::LoadRobotModel(urdf_path), mb.names,
                                          mb.pattern.knee_min_rad);
    // The MuJoCo plant's own model (plants/gtx3_mujoco/mujoco_physics.h).
    const std::string xml = gaitproof::gtx3::MujocoModelXml(spec, kin, urdf_path);
    std::string tmp = (std::filesystem::temp_directory_path() / "gaitproof_gtx3_peer_XXXXXX").string();
    const int fd = mkstemp(tmp.data());
    if (fd < 0) throw std::runtime_error("cannot create a temporary file");
    if (write(fd, xml.data(), xml.size()) != static_cast<ssize_t>(xml.size())) throw std::runtime_error("cannot write MJCF");
    close(fd);
    char err[1000] = "";
    m_ = mj_loadXML(tmp.c_str(), nullptr, err, sizeof err);
    std::filesystem::remove(tmp);
    if (m_ == nullptr) throw std::runtime_error(std::string("MuJoCo peer: ") + err);
    if (const char* out = std::getenv("GAITPROOF_MUJOCO_MJCF")) mj_saveLastXML(out, m_, err, sizeof err);
    std::vector<std::string> joints = mb.names.right_leg_joints;
    joints.insert(joints.end(), mb.names.left_leg_joints.begin(), mb.names.left_leg_joints.end());
    d_ = mj_makeData(m_);
    torso_ = mj_name2id(m_, mjOBJ_BODY, mb.names.torso_link.c_str());
    if (torso_ < 0 || joints.size() != 12 || m_->nu != 12)
      throw std::runtime_error("MuJoCo peer: torso or servo joints missing");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, joints[i].c_str());
      if (j < 0) throw std::runtime_error("MuJoCo peer: no joint " + joints[i]);
      qadr_[i] = m_->jnt_qposadr[j];
      dadr_[i] = m_->jnt_dofadr[j];
    }
    root_q_ = m_->jnt_qposadr[m_->body_jntadr[torso_]];
    root_d_ = m_->jnt_dofadr[m_->body_jntadr[torso_]];
  }
  ~MujocoPeer() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoPeer(const MujocoPeer&) = delete;
  MujocoPeer& operator=(const MujocoPeer&) = delete;

  int moving_bodies() const { return m_->nbody - 1; }
  int dof() const { return m_->nv; }
  double mass_kg() const { return mj_getTotalmass(m_); }
  double step_s() const { return m_->opt.timestep; }
  double torso_z() const { return d_->xpos[3 * torso_ + 2]; }
  gaitproof::Vec3 torso_p() const {
    return gaitproof::Vec3(d_->xpos[3 * torso_], d_->xpos[3 * torso_ + 1], d_->xpos[3 * torso_ + 2]);
  }
  int ncon() const { return d_->ncon; }
  int warnings() const {
    int n = 0;
    for (int i = 0; i < mjNWARNING; ++i) n += d_->warning[i].number;
    return n;
  }

  /// The plant's initial state; `moving` false: at rest (the standing variant).
  void Reset(const Gtx3Recording& rec, bool moving) {
    mj_resetData(m_, d_);
    const Eigen::Quaterniond quat(rec.torso_R0);
    for (int k = 0; k < 3; ++k) d_->qpos[root_q_ + k] = rec.torso_p0[k];
    d_->qpos[root_q_ + 3] = quat.w();
    d_->qpos[root_q_ + 4] = quat.x();
    d_->qpos[root_q_ + 5] = quat.y();
    d_->qpos[root_q_ + 6] = quat.z();
    for (std::size_t i = 0; i < 12; ++i) {
      d_->qpos[qadr_[i]] = rec.q0[i];
      d_->qvel[dadr_[i]] = moving ? rec.qdot0[i] : 0.0;
    }
    if (moving) {
      // The plant starts with zero torso rate; the base translational velocity is the one that
      // gives the plant's initial COM velocity (it adds one to one to the COM velocity).
      mj_forward(m_, d_);
      mj_subtreeVel(m_, d_);
      for (int k = 0; k < 3; ++k) d_->qvel[root_d_ + k] = rec.com_vel0[k] - d_->subtree_linvel[k];
    }
    mj_forward(m_, d_);
  }

  /// One step with servo targets `target` and push `push_W` on the torso COM.
  void Step(const std::array<double, 12>& target, const gaitproof::Vec3& push_W) {
    for (std::size_t i = 0; i < 12; ++i)
      d_->ctrl[i] = gaitproof::gtx3::ServoTorque(servo_, target[i], 1.0, d_->qpos[qadr_[i]], d_->qvel[dadr_[i]],
                                                 nullptr, nullptr);
    for (int k = 0; k < 3; ++k) d_->xfrc_applied[6 * torso_ + k] = push_W[k];  // at the body COM
    mj_step(m_, d_);
  }

 private:
  gaitproof::ServoSpec servo_;
  mjModel* m_{nullptr};
  mjData* d_{nullptr};
  int torso_{-1};
  int root_q_{0}, root_d_{0};
  std::array<int, 12> qadr_{}, dadr_{};
};

enum class PeerWorkload { kWalkReplay, kStanding };

void BM_Gtx3MujocoPeer(benchmark::State& state, PeerWorkload workload) {
  using namespace gaitproof;
  const Gtx3RobotSpec spec = LoadSpec();
  const Gtx3Recording& rec = Recording();
  MujocoPeer peer(spec);
  const bool walk = workload == PeerWorkload::kWalkReplay;
  // Standing: the walk's push times, 5 N forward (+x), PD holding the initial pose.
  Gtx3Recording standing;
  if (!walk) {
    standing.latency_s = rec.latency_s;
    standing.q0 = rec.q0;
    standing.torso_p0 = rec.torso_p0;
    standing.torso_R0 = rec.torso_R0;
    standing.pushes = rec.pushes;
    for (Push& p : standing.pushes) p.force_W = Vec3(kStandingPush_N, 0.0, 0.0);
  }
  const Gtx3Recording& run = walk ? rec : standing;
  const double h = peer.step_s();
  const int n = static_cast<int>(std::lround(kEpisode_s / h));
  const int steps_per_tick = static_cast<int>(std::lround(ControllerOptions{}.period_s / h));
  double wall = 0.0, simulated = 0.0, ncon_sum = 0.0, dev_1s = 0.0, dev_end = 0.0;
  std::int64_t steps = 0;
  bool first = true;
  for (auto _ : state) {
    peer.Reset(run, walk);
    std::size_t cursor = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) {
      const double t_mid = (k + 0.5) * h;
      peer.Step(run.TargetAt(t_mid, &cursor), run.PushAt(t_mid));
      ncon_sum += peer.ncon();
      // Torso distance from the plant's over the first second (first iteration only; the
      // comparison reads the state, it is not timed apart: two subtractions per tick).
      if (walk && first && (k + 1) % steps_per_tick == 0 && (k + 1) * h <= 1.0 + 1e-9) {
        const std::size_t tick = static_cast<std::size_t>((k + 1) / steps_per_tick - 1);
        if (tick < rec.torso_p_end_tick.size())
          dev_1s = std::max(dev_1s, (peer.torso_p() - rec.torso_p_end_tick[tick]).norm());
      }
    }
    if (walk && !rec.torso_p_end_tick.empty()) dev_end = (peer.torso_p() - rec.torso_p_end_tick.back()).norm();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += n * h;
    steps += n;
    first = false;
  }
  const double rtf = simulated / wall;
  state.counters["rtf"] = rtf;
  const bool from_spec = g_spec_rtf > 0.0;
  const double ours = from_spec ? g_spec_rtf : kEpisode_s / rec.wall_s;
  state.counters["ours_rtf"] = ours;
  state.counters["ours_rtf_from_spec_case"] = from_spec ? 1.0 : 0.0;
  state.counters["ratio_ours_over_mujoco"] = ours / rtf;
  state.counters["torso_z_end_m"] = peer.torso_z();
  state.counters["ours_torso_z_end_m"] = rec.torso_z_end_m;
  state.counters["ncon_mean"] = ncon_sum / static_cast<double>(steps);
  if (walk) {
    state.counters["torso_dev_1s_mm"] = 1e3 * dev_1s;
    state.counters["torso_dev_end_mm"] = 1e3 * dev_end;
    state.counters["replay_mismatch_ticks"] = rec.target_mismatches;
  }
  state.counters["mass_kg"] = peer.mass_kg();
  state.counters["ours_mass_kg"] = rec.model_mass_kg;
  state.counters["bodies"] = peer.moving_bodies();
  state.counters["ours_bodies"] = rec.model_bodies;
  state.counters["dof"] = peer.dof();
  state.counters["mj_warnings"] = peer.warnings();
  if (!rec.ok) state.SkipWithError("the recorded plant episode failed");
}
BENCHMARK_CAPTURE(BM_Gtx3MujocoPeer, mujoco_walk_replay, PeerWorkload::kWalkReplay)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Gtx3MujocoPeer, mujoco_standing_push, PeerWorkload::kStanding)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
#endif  // GAITPROOF_HAVE_MUJOCO

}  // namespace

BENCHMARK_MAIN();
