#include "plants/gtx3/gtx3_plant.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

#include "core/error.h"
#include "plants/gtx3/estimator.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/multibody.h"
#include "plants/gtx3/pattern_generator.h"

namespace gaitproof {
namespace gtx3 {
namespace {

/// multibody.urdf: an absolute path as given, a relative one from the repository root.
std::string UrdfPath(const std::string& repo_root, const std::string& urdf) {
  if (!urdf.empty() && urdf.front() == '/') return urdf;
  return repo_root + "/" + urdf;
}

/// The robot as built must weigh what its spec says (`mass_kg`, the mass the controller's
/// model and the reports use) to within kUrdfMassTolerance: a URDF of another robot, or with a
/// link's mass mistyped, is refused rather than walked.
constexpr double kUrdfMassTolerance = 0.10;

RobotModel CheckedModel(const Gtx3RobotSpec& spec, const std::string& repo_root) {
  const std::string path = UrdfPath(repo_root, spec.multibody.urdf);
  RobotModel model = LoadRobotModel(path);
  const double m = model.TotalMass();
  if (!(std::abs(m - spec.mass_kg) <= kUrdfMassTolerance * spec.mass_kg))
    throw InputError(path + ": the URDF's links weigh " + std::to_string(m) + " kg in all, the robot spec's mass_kg is " +
                     std::to_string(spec.mass_kg) + " kg (they must agree within 10 %)");
  return model;
}


constexpr double kTimeEps = 1e-9;
constexpr double kTwoPi = 6.283185307179586;
/// Step used to differentiate the start-up posture with respect to the COM position [s].
constexpr double kStartupDiffStep_s = 1e-4;

enum class FaultKind { kGyroBias, kGyroNoise, kAccelBias, kAccelNoise, kServoDelay, kServoScale,
                       kMass, kComOffset, kFriction };

struct ActiveFault {
  ChannelFault f;
  FaultKind kind{FaultKind::kGyroBias};
  int servo{-1};
  FaultEvidence ev;
  bool Active(double t) const { return t >= f.t_start_s - kTimeEps && t < f.t_end_s - kTimeEps; }
  void Record(double t, double effect) {
    if (!(effect > 0.0)) return;
    if (!ev.t_active_s) ev.t_active_s = t;
    ev.max_abs_effect = std::max(ev.max_abs_effect, effect);
  }
};

struct Issued {
  double t_s;
  JointVector q;
};

class Gtx3Plant final : public Plant {
 public:
  Gtx3Plant(const Gtx3RobotSpec& spec, const std::string& repo_root, std::string name,
            const Gtx3PhysicsFactory& physics)
      : name_(std::move(name)),
        spec_(spec),
        kin_(CheckedModel(spec, repo_root), spec.multibody.names,
             spec.multibody.pattern.knee_min_rad),
        mb_(physics(kin_, spec, UrdfPath(repo_root, spec.multibody.urdf))),
        pg_(kin_, spec),
        est_(kin_, spec),
        imu_(spec.multibody.imu),
        omega0_(DeriveGait(spec).C),
        model_feedback_(spec.multibody.estimator.feedback == "model_blend") {
    const auto& names = spec.multibody.names;
    for (const auto& n : names.right_leg_joints) servo_names_.push_back(n);
    for (const auto& n : names.left_leg_joints) servo_names_.push_back(n);
    Reset(InitialState{}, RandomStream(0, 0, "plant/gtx3/construct"));
  }

  std::string Name() const override { return name_; }

  std::vector<std::string> FaultChannels() const override {
    std::vector<std::string> ch{"push.com", "push.torso", "imu.gyro", "imu.accel", "model.mass", "model.com",
                                "ground.friction"};
    for (const auto& n : servo_names_) ch.push_back("servo." + n);
    return ch;
  }

  void Reset(const InitialState& initial, const RandomStream& rng) override {
    const Side sup = initial.support;
    const double lam = Lambda(sup);
    const LimitsSpec& lim = spec_.limits;
    // The previous support foot, where a nominal step would have left it (COM midway).
    const Vec2 swing0(std::clamp(2.0 * initial.com_A.x(), -lim.step_length_max_m, lim.step_length_max_m),
                      lam * std::clamp(lam * 2.0 * initial.com_A.y(), lim.step_width_m.lo, lim.step_width_m.hi));
    pg_.Reset(sup, initial.com_A, initial.com_vel_A, swing0);
    const JointVector q0 = pg_.PostureNow();
    const Iso3 X0 = pg_.torso_A();
    PatternGenerator ahead = pg_;
    ahead.Reset(sup, initial.com_A + kStartupDiffStep_s * initial.com_vel_A, initial.com_vel_A, swing0);
    const JointVector q1 = ahead.PostureNow();
    const JointVector qdot = (q1 - q0) / kStartupDiffStep_s;
    const V3 v_T = (ahead.torso_A().translation() - X0.translation()) / kStartupDiffStep_s;
    mb_->SetState(0.0, X0, V3::Zero(), v_T, q0, qdot);
    imu_.Reset(rng.Derive("imu"));
    est_.Reset(X0.linear(), sup, Encoders(q0), initial.com_vel_A);
    heading_commanded_ = est_.heading_rad();
    t_ = 0.0;
    step_count_ = 0;
    delay_.clear();
    delay_.push_back({-std::numeric_limits<double>::infinity(), q0});
    applied_q_ = q0;
    last_cmd_ = q0;
    next_imu_t_ = imu_.period_s();
    pushes_.clear();
    faults_.clear();
    applied_push_.setZero();
    applied_scale_.setOnes();
    applied_dm_ = 0.0;
    applied_dm_at_.setZero();
    applied_com_shift_.setZero();
    applied_friction_ = 1.0;
    fall_hold_ = false;
    fall_ticks_ = 0;
    truth_ = Truth{};
    truth_.support = sup;
    truth_support_ = sup;
    t_exchange_ = 0.0;
    truth_steps_ = 0;
    zmp_valid_ = true;
    foot_contact_ = {true, true};
    UpdateTruth(SolverStatus::kOk);
  }

  Feedback GetFeedback() override {
    if (!model_feedback_) return est_.MakeFeedback(t_, step_count_, pg_.pivot_A());
    Feedback fb;
    fb.t_s = t_;
    fb.support = pg_.support();
    fb.step_count = step_count_;
    fb.com_A = pg_.com_ref_A();
    fb.com_vel_A = pg_.com_ref_vel_A();
    return fb;
  }

  void AddPush(const Push& push) override { pushes_.push_back(push); }

  void AddChannelFault(const ChannelFault& fault) override {
    ActiveFault a;
    a.f = fault;
    a.ev.fault_index = faults_.size();
    const std::size_t n = fault.value.size();
    auto need = [&](std::size_t k, bool ok) {
      if (n != k || !ok)
        throw InputError("plant '" + name_ + "': fault on '" + fault.channel + "' of type '" + fault.type + "' needs " +
                         std::to_string(k) + " value(s) in range");
    };
    auto finite = [&]() {
      for (double v : fault.value)
        if (!std::isfinite(v)) return false;
      return true;
    };
    const std::string& c = fault.channel;
    const std::string& t = fault.type;
    if ((c == "imu.gyro" || c == "imu.accel") && t == "bias") {
      need(3, finite());
      a.kind = c == "imu.gyro" ? FaultKind::kGyroBias : FaultKind::kAccelBias;
    } else if ((c == "imu.gyro" || c == "imu.accel") && t == "noise") {
      need(1, finite() && fault.value[0] >= 0.0);
      a.kind = c == "imu.gyro" ? FaultKind::kGyroNoise : FaultKind::kAccelNoise;
    } else if (c.rfind("servo.", 0) == 0 && (t == "delay" || t == "scale")) {
      const auto it = std::find(servo_names_.begin(), servo_names_.end(), c.substr(6));
      if (it == servo_names_.end()) Plant::AddChannelFault(fault);
      a.servo = static_cast<int>(it - servo_names_.begin());
      need(1, finite() && fault.value[0] >= 0.0);
      a.kind = t == "delay" ? FaultKind::kServoDelay : FaultKind::kServoScale;
    } else if (c == "model.mass" && t == "bias") {
      if (n != 1) need(4, finite());
      need(n, finite() && fault.value[0] > -spec_.mass_kg);
      a.kind = FaultKind::kMass;
    } else if (c == "model.com" && t == "bias") {
      need(3, finite());
      a.kind = FaultKind::kComOffset;
    } else if (c == "ground.friction" && t == "scale") {
      need(1, finite() && fault.value[0] >= 0.0);
      a.kind = FaultKind::kFriction;
    } else {
      Plant::AddChannelFault(fault);  // throws InputError
    }
    faults_.push_back(a);
  }

  std::vector<FaultEvidence> Evidence() const override {
    std::vector<FaultEvidence> out;
    for (const ActiveFault& a : faults_) out.push_back(a.ev);
    return out;
  }

  void Advance(const StepCommand& command, double dt_s) override {
    const double t_end = t_ + dt_s;
    if (truth_.solver != SolverStatus::kOk) {  // a failed episode stays failed, time still runs
      t_ = t_end;
      truth_.t_s = t_;
      return;
    }
    JointVector q_cmd = last_cmd_;
    if (!fall_hold_) {
      // Heading hold: the support sole's estimated yaw against the commanded step yaws' sum.
      pg_.SetHeadingError(est_.heading_ready() ? std::remainder(est_.heading_rad() - heading_commanded_, kTwoPi) : 0.0);
      q_cmd = pg_.Tick(command, dt_s);
      est_.SetComAcceleration(pg_.com_ref_acc_A());
    }
    last_cmd_ = q_cmd;
    delay_.push_back({t_, q_cmd});
    SolverStatus st = SolverStatus::kOk;
    double now = t_;
    while (now < t_end - kTimeEps && st == SolverStatus::kOk) {
      ApplyInputs(now);
      const double hard = std::min(t_end, NextEdge(now));
      while (next_imu_t_ <= hard + kTimeEps && st == SolverStatus::kOk) {
        // The sample clock accumulates rounding: never ask for a report past the hard stop.
        st = mb_->StepTo(std::min(next_imu_t_, hard), hard);
        if (st == SolverStatus::kOk) SampleImu(next_imu_t_);
        next_imu_t_ += imu_.period_s();
      }
      if (st == SolverStatus::kOk && mb_->time_s() < hard - kTimeEps) st = mb_->StepTo(hard, hard);
      now = hard;
    }
    t_ = t_end;
    if (st == SolverStatus::kOk) {
      const JointVector q_enc = Encoders(mb_->q());
      est_.Tick(q_enc, pg_.pivot_A(), dt_s);
      if (!fall_hold_ && (est_.TouchdownDetected(pg_.swing_phase()) || pg_.touchdown_time_reached())) {
        heading_commanded_ += pg_.commanded_step_yaw_rad();
        pg_.Exchange();
        est_.Exchange(q_enc);
        ++step_count_;
      }
      if (!fall_hold_) pg_.Correct(est_.com_A(), est_.com_vel_A());
      const EstimatorSpec& es = spec_.multibody.estimator;
      fall_ticks_ = est_.tilt_rad() > es.fall_tilt_rad && est_.last_gyro().norm() > es.fall_rate_radps ? fall_ticks_ + 1
                                                                                                       : 0;
      if (fall_ticks_ >= es.fall_ticks) fall_hold_ = true;
      // Drop issued commands no servo can still be waiting for.
      while (delay_.size() > 2 && delay_[1].t_s + MaxLatency() < t_ - dt_s) delay_.pop_front();
    }
    UpdateTruth(st);
  }

  const Truth& GetTruth() const override { return truth_; }

  PlantCounters Counters() const override { return mb_->counters(); }

  /// The floating base (the torso, the URDF's root link) in {W} and the true joint angles.
  void AppendTraceColumns(std::vector<std::string>* names, std::vector<double>* values) const override {
    if (names) {
      for (const char* n : {"base_x_W", "base_y_W", "base_z_W", "base_qw", "base_qx", "base_qy", "base_qz"})
        names->emplace_back(n);
      for (const auto& n : servo_names_) names->push_back("q_" + n);
    }
    if (!values) return;
    const Iso3 T = mb_->TorsoPose();
    const Eigen::Quaterniond r(T.linear());
    values->insert(values->end(), {T.translation().x(), T.translation().y(), T.translation().z(), r.w(), r.x(),
                                   r.y(), r.z()});
    const JointVector q = mb_->q();
    for (int i = 0; i < kNumServos; ++i) values->push_back(q[i]);
  }

  void Internals(Gtx3Internals* out) const {
    out->pg_support = pg_.support();
    out->com_ref_A = pg_.com_ref_A();
    out->com_ref_vel_A = pg_.com_ref_vel_A();
    out->pivot_A = pg_.pivot_A();
    out->swing_ref_A = pg_.swing_ref_A();
    out->swing_phase = pg_.swing_phase();
    out->ik_saturated = pg_.ik_saturated();
    out->est_com_A = est_.com_A();
    out->est_com_vel_A = est_.com_vel_A();
    out->est_tilt_rad = est_.tilt_rad();
    out->est_swing_height_m = est_.swing_height_m();
    out->est_swing_A = est_.swing_xy_A();
    out->fall_hold = fall_hold_;
    auto roll_pitch = [](const Mat3& R) { return Vec2(std::atan2(R(2, 1), R(2, 2)), std::asin(-R(2, 0))); };
    out->torso_roll_pitch = roll_pitch(mb_->TorsoPose().linear());
    for (Side s : {Side::kRight, Side::kLeft}) {
      const Mat3 R = mb_->LinkPose(kin_.foot_link(s)).linear();
      out->foot_roll_pitch[FootIndex(s)] = roll_pitch(R);
      out->foot_yaw_W[FootIndex(s)] = std::atan2(R(1, 0), R(0, 0));
      const Eigen::Isometry3d X = mb_->LinkPose(kin_.foot_link(s));
      Vec3 sum = Vec3::Zero();
      for (const V3& p : kin_.sole_points_F()) sum += X * p;
      out->sole_centre_W[FootIndex(s)] = sum / static_cast<double>(kin_.sole_points_F().size());
    }
    out->heading_est_rad = est_.heading_rad();
    out->heading_drift_radps = est_.heading_drift_radps();
    out->heading_ready = est_.heading_ready();
    out->heading_commanded_rad = heading_commanded_;
    static_assert(kNumServos == 12, "Gtx3Internals holds 12 servos");
    const JointVector q = mb_->q(), qdot = mb_->qdot();
    for (int i = 0; i < kNumServos; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      out->servo_command[k] = last_cmd_[i];
      out->servo_target[k] = applied_q_[i];
      out->joint_q[k] = q[i];
      out->joint_qdot[k] = qdot[i];
    }
    out->push_W = applied_push_;
    const Iso3 T = mb_->TorsoPose();
    out->torso_position_W = T.translation();
    out->torso_rotation_W = T.linear();
  }

 private:
  JointVector Encoders(const JointVector& q) const {
    const double d = kTwoPi / spec_.multibody.servo.encoder_counts_per_rev;
    JointVector out;
    for (int i = 0; i < kNumServos; ++i) out[i] = d * std::round(q[i] / d);
    return out;
  }

  double Latency(int servo, double t) const {
    double lat = spec_.multibody.servo.latency_s;
    for (const ActiveFault& a : faults_)
      if (a.kind == FaultKind::kServoDelay && a.servo == servo && a.Active(t)) lat += a.f.value[0];
    return lat;
  }
  double MaxLatency() const {
    double extra = 0.0;
    for (const ActiveFault& a : faults_)
      if (a.kind == FaultKind::kServoDelay) extra = std::max(extra, a.f.value[0]);
    return spec_.multibody.servo.latency_s + extra;
  }

  /// Target of servo i at time t for latency lat: the newest command issued at or before t − lat.
  double TargetAt(int i, double t, double lat) const {
    for (auto it = delay_.rbegin(); it != delay_.rend(); ++it)
      if (it->t_s + lat <= t + kTimeEps) return it->q[i];
    return delay_.front().q[i];
  }

  /// The next time after t at which an input changes (servo command arrival, push or fault edge).
  double NextEdge(double t) const {
    double next = std::numeric_limits<double>::infinity();
    auto consider = [&](double e) {
      if (e > t + kTimeEps) next = std::min(next, e);
    };
    for (int i = 0; i < kNumServos; ++i) {
      const double lat = Latency(i, t);
      for (const Issued& c : delay_) consider(c.t_s + lat);
    }
    for (const Push& p : pushes_) {
      consider(p.t_start_s);
      consider(p.t_start_s + p.duration_s);
    }
    for (const ActiveFault& a : faults_) {
      consider(a.f.t_start_s);
      consider(a.f.t_end_s);
    }
    return next;
  }

  void ApplyInputs(double t) {
    JointVector q = applied_q_;
    JointVector scale = JointVector::Ones();
    for (int i = 0; i < kNumServos; ++i) q[i] = TargetAt(i, t, Latency(i, t));
    double dm = 0.0;
    V3 dm_moment = V3::Zero(), com_shift = V3::Zero();
    double friction = 1.0;
    const V3 torso_com = kin_.model().links[0].com_L;
    for (ActiveFault& a : faults_) {
      if (!a.Active(t)) continue;
      switch (a.kind) {
        case FaultKind::kServoDelay: {
          const double clean = TargetAt(a.servo, t, spec_.multibody.servo.latency_s);
          a.Record(t, std::abs(q[a.servo] - clean));
          break;
        }
        case FaultKind::kServoScale:
          scale[a.servo] *= a.f.value[0];
          a.Record(t, std::abs(a.f.value[0] - 1.0) * spec_.multibody.servo.stall_torque_Nm);
          break;
        case FaultKind::kMass: {
          const V3 at = a.f.value.size() == 4 ? V3(a.f.value[1], a.f.value[2], a.f.value[3]) : torso_com;
          dm += a.f.value[0];
          dm_moment += a.f.value[0] * at;
          a.Record(t, std::abs(a.f.value[0]));
          break;
        }
        case FaultKind::kComOffset:
          com_shift += V3(a.f.value[0], a.f.value[1], a.f.value[2]);
          a.Record(t, com_shift.norm());
          break;
        case FaultKind::kFriction:
          friction *= a.f.value[0];
          a.Record(t, std::abs(a.f.value[0] - 1.0));
          break;
        default:
          break;
      }
    }
    V3 push = V3::Zero();
    for (const Push& p : pushes_)
      if (t >= p.t_start_s - kTimeEps && t < p.t_start_s + p.duration_s - kTimeEps) push += p.force_W;
    if (q != applied_q_) {
      applied_q_ = q;
      mb_->SetServoTargets(q);
    }
    if (scale != applied_scale_) {
      applied_scale_ = scale;
      mb_->SetServoTorqueScale(scale);
    }
    if (push != applied_push_) {
      applied_push_ = push;
      mb_->SetPushForce(push);
    }
    const V3 dm_at = dm != 0.0 ? V3(dm_moment / dm) : V3::Zero();
    if (dm != applied_dm_ || dm_at != applied_dm_at_ || com_shift != applied_com_shift_) {
      applied_dm_ = dm;
      applied_dm_at_ = dm_at;
      applied_com_shift_ = com_shift;
      mb_->SetModelError(dm, dm_at, com_shift);
    }
    if (friction != applied_friction_) {
      applied_friction_ = friction;
      mb_->SetFrictionScale(friction);
    }
  }

  void SampleImu(double t) {
    const ImuIdeal ideal = mb_->Imu();
    ImuCorruption corr;
    for (ActiveFault& a : faults_) {
      if (!a.Active(t)) continue;
      if (a.kind == FaultKind::kGyroBias) corr.gyro_bias += V3(a.f.value[0], a.f.value[1], a.f.value[2]);
      if (a.kind == FaultKind::kAccelBias) corr.accel_bias += V3(a.f.value[0], a.f.value[1], a.f.value[2]);
      if (a.kind == FaultKind::kGyroNoise) corr.gyro_noise_scale *= a.f.value[0];
      if (a.kind == FaultKind::kAccelNoise) corr.accel_noise_scale *= a.f.value[0];
    }
    ImuSample clean, faulted;
    imu_.Measure(ideal, corr, &clean, &faulted);
    const double dg = (faulted.gyro_radps - clean.gyro_radps).cwiseAbs().maxCoeff();
    const double da = (faulted.accel_mps2 - clean.accel_mps2).cwiseAbs().maxCoeff();
    for (ActiveFault& a : faults_) {
      if (!a.Active(t)) continue;
      if (a.kind == FaultKind::kGyroBias || a.kind == FaultKind::kGyroNoise) a.Record(t, dg);
      if (a.kind == FaultKind::kAccelBias || a.kind == FaultKind::kAccelNoise) a.Record(t, da);
    }
    est_.ImuUpdate(faulted);
  }

  void UpdateTruth(SolverStatus st) {
    truth_.t_s = t_;
    truth_.solver = st;
    if (st != SolverStatus::kOk) return;
    const ContactSpec& cs = spec_.multibody.contact;
    mb_->Contacts(&contacts_);
    std::array<double, 2> fz{0.0, 0.0};
    double fz_all = 0.0;
    Vec2 moment(0.0, 0.0);
    bool non_foot = false;
    for (const SphereContact& c : contacts_) {
      if (c.foot < 0) {
        if (c.force_W.norm() > cs.non_foot_threshold_N) non_foot = true;
        continue;
      }
      const double f = std::max(0.0, c.force_W.z());
      fz[static_cast<std::size_t>(c.foot)] += f;
      fz_all += f;
      moment += f * c.point_W.head<2>();
    }
    for (int k = 0; k < 2; ++k) {
      const std::size_t ks = static_cast<std::size_t>(k);
      if (foot_contact_[ks] && fz[ks] < cs.foot_off_N) foot_contact_[ks] = false;
      if (!foot_contact_[ks] && fz[ks] > cs.foot_on_N) foot_contact_[ks] = true;
      const Side s = k == 0 ? Side::kRight : Side::kLeft;
      const Iso3 X = mb_->LinkPose(kin_.foot_link(s));
      truth_.feet[ks].pose.p_W = X.translation().head<2>();
      truth_.feet[ks].pose.yaw_rad = std::atan2(X.linear()(1, 0), X.linear()(0, 0));
      truth_.feet[ks].in_contact = foot_contact_[ks];
    }
    const double weight = spec_.mass_kg * spec_.gravity_mps2;
    if (zmp_valid_ && fz_all < cs.zmp_valid_off_weight_fraction * weight) zmp_valid_ = false;
    if (!zmp_valid_ && fz_all > cs.zmp_valid_on_weight_fraction * weight) zmp_valid_ = true;
    truth_.zmp_valid = zmp_valid_;
    if (fz_all > 0.0) truth_.zmp_W = moment / fz_all;
    truth_.zmp_saturated = pg_.zmp_saturated();
    // Truth support: the stance foot changes when the old one leaves the ground while the other
    // is down (in double support the older stance foot is reported).
    const Side other = Other(truth_support_);
    if (foot_contact_[static_cast<std::size_t>(FootIndex(other))] &&
        !foot_contact_[static_cast<std::size_t>(FootIndex(truth_support_))]) {
      truth_support_ = other;
      ++truth_steps_;
      t_exchange_ = t_;
    }
    truth_.support = truth_support_;
    truth_.step_count = truth_steps_;
    truth_.t_since_exchange_s = t_ - t_exchange_;
    truth_.com_W = mb_->Com();
    truth_.com_vel_W = mb_->ComVelocity();
    truth_.omega0_radps = omega0_;
    truth_.g_eff_mps2 = spec_.gravity_mps2 - applied_push_.z() / spec_.mass_kg;
    const Iso3 T = mb_->TorsoPose();
    truth_.tilt_rad = std::atan2(std::hypot(T.linear()(0, 2), T.linear()(1, 2)), T.linear()(2, 2));
    truth_.com_height_m = truth_.com_W.z();
    truth_.non_foot_contact = non_foot;
  }

  std::string name_;
  Gtx3RobotSpec spec_;
  Kinematics kin_;
  std::unique_ptr<Physics> mb_;  ///< the engine below the robot software (physics.h)
  PatternGenerator pg_;
  Estimator est_;
  ImuModel imu_;
  double omega0_;
  bool model_feedback_;
  std::vector<std::string> servo_names_;

  double t_{0.0};
  std::int64_t step_count_{0};
  std::deque<Issued> delay_;
  JointVector applied_q_{JointVector::Zero()};
  JointVector last_cmd_{JointVector::Zero()};
  JointVector applied_scale_{JointVector::Ones()};
  V3 applied_push_{V3::Zero()};
  double applied_dm_{0.0};
  V3 applied_dm_at_{V3::Zero()};
  V3 applied_com_shift_{V3::Zero()};
  double applied_friction_{1.0};
  double next_imu_t_{0.0};
  std::vector<Push> pushes_;
  std::vector<ActiveFault> faults_;
  bool fall_hold_{false};
  int fall_ticks_{0};
  double heading_commanded_{0.0};  ///< {W} yaw the support sole should have: the commanded step yaws summed

  Truth truth_;
  Side truth_support_{Side::kRight};
  std::int64_t truth_steps_{0};
  double t_exchange_{0.0};
  bool zmp_valid_{true};
  std::array<bool, 2> foot_contact_{true, true};
  std::vector<SphereContact> contacts_;
};

}  // namespace
}  // namespace gtx3

std::unique_ptr<Plant> MakeGtx3Plant(const Gtx3RobotSpec& spec, const std::string& repo_root) {
  return MakeGtx3PlantOn(spec, repo_root, "gtx3",
                         [](const gtx3::Kinematics& kin, const Gtx3RobotSpec& s, const std::string&) {
                           return std::make_unique<gtx3::Multibody>(kin, s.multibody, s.gravity_mps2);
                         });
}

std::unique_ptr<Plant> MakeGtx3PlantOn(const Gtx3RobotSpec& spec, const std::string& repo_root,
                                       const std::string& name, const Gtx3PhysicsFactory& physics) {
  return std::make_unique<gtx3::Gtx3Plant>(spec, repo_root, name, physics);
}

bool ReadGtx3Internals(const Plant& plant, Gtx3Internals* out) {
  const auto* p = dynamic_cast<const gtx3::Gtx3Plant*>(&plant);
  if (!p) return false;
  p->Internals(out);
  return true;
}

}  // namespace gaitproof
