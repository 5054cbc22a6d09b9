// The semi-implicit stepper against Simbody's error-controlled CPodes: the same open-loop
// motion (servo targets stepped, a push, contact with the floor) integrated both ways.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/robot_spec.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/multibody.h"
#include "plants/gtx3/pattern_generator.h"

using namespace gaitproof;
using namespace gaitproof::gtx3;

namespace {

Gtx3RobotSpec Spec() { return LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml"); }

Kinematics SpecKinematics(const Gtx3RobotSpec& spec) {
  return Kinematics(LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf),
                    spec.multibody.names, spec.multibody.pattern.knee_min_rad);
}

struct Sample {
  V3 com{V3::Zero()};
  V3 torso_p{V3::Zero()};
  JointVector q{JointVector::Zero()};
  V3 gyro{V3::Zero()};
  V3 accel{V3::Zero()};
  Mat3 torso_R{Mat3::Identity()};
};

/// Stands in double support, steps every servo target by a fixed offset at 0.1 s, pushes the
/// torso for 0.1 s from 0.2 s, and samples the state every 0.05 s up to `t_end_s`.
std::vector<Sample> Run(const Gtx3RobotSpec& spec, const MultibodySpec& ms, double t_end_s) {
  const Kinematics kin(LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + ms.urdf), ms.names,
                       ms.pattern.knee_min_rad);
  PatternGenerator pg(kin, spec);
  pg.Reset(Side::kRight, Vec2(0.0, 0.05), Vec2(0, 0), Vec2(0.0, 0.1));
  const JointVector q0 = pg.PostureNow();
  Multibody mb(kin, ms, spec.gravity_mps2);
  mb.SetState(0.0, pg.torso_A(), V3::Zero(), V3::Zero(), q0, JointVector::Zero());
  std::vector<Sample> out;
  for (int k = 1; 0.05 * k <= t_end_s + 1e-9; ++k) {
    const double t = 0.05 * k;
    if (std::abs(t - 0.15) < 1e-9) {
      JointVector target = q0;
      for (int i = 0; i < kNumServos; ++i) target[i] += 0.05 * ((i % 3) - 1.0);
      mb.SetServoTargets(target);
    }
    if (std::abs(t - 0.25) < 1e-9) mb.SetPushForce(V3(8.0, -6.0, 0.0));
    if (std::abs(t - 0.35) < 1e-9) mb.SetPushForce(V3::Zero());
    const SolverStatus st = mb.StepTo(t);
    INFO(mb.last_error());
    REQUIRE(st == SolverStatus::kOk);
    const ImuIdeal imu = mb.Imu();
    out.push_back({mb.Com(), V3(mb.TorsoPose().translation()), mb.q(), imu.gyro_radps, imu.specific_force_mps2,
                   mb.TorsoPose().linear()});
  }
  return out;
}

struct Diff {
  double com_m{0.0};
  double joint_rad{0.0};
  double accel_mps2{0.0};  ///< IMU specific force, after the first sample (the settle onto the floor)
  double attitude_rad{0.0};  ///< torso orientation (angle of the relative rotation)
};

/// Largest differences over the run.
Diff MaxDiff(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  Diff d;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    d.com_m = std::max(d.com_m, (a[i].com - b[i].com).norm());
    d.joint_rad = std::max(d.joint_rad, (a[i].q - b[i].q).cwiseAbs().maxCoeff());
    if (i > 0) d.accel_mps2 = std::max(d.accel_mps2, (a[i].accel - b[i].accel).norm());
    d.attitude_rad = std::max(d.attitude_rad, Eigen::AngleAxisd(a[i].torso_R.transpose() * b[i].torso_R).angle());
  }
  return d;
}

}  // namespace

// Reference: CPodes at accuracy 1e-7 with the same model (no armature), or with the geared
// rotor, of which joint_space is the N → ∞ limit. Measured (0.6 s, COM / joints / IMU):
//   none, h 0.4 → 0.1 ms: 79 → 20 µm, 0.24 → 0.06 mrad (first order);
//   joint_space vs geared rotor, h 1 ms (the spec's step): COM 0.19 mm, torso attitude 0.96 mrad,
//   joints 0.68 mrad, IMU 0.90 m/s² (the same to six digits before and after the stepper moved
//   to its own tree dynamics).
// The scenario's standing posture is its own (the pattern's COM height 0.245 m, the walking
// posture these figures were first measured in), so that they do not move with the shipped
// gait posture. At the shipped 0.225 m the same comparison gives COM 0.14 mm, attitude
// 0.83 mrad, joints 0.68 mrad and IMU 1.88 m/s² (sampled every 50 ms, contact vibration).
TEST_CASE("gtx3 semi-implicit stepper converges to CPodes with the same model", "[gtx3][integrator]") {
  Gtx3RobotSpec spec = Spec();
  spec.multibody.pattern.com_height_m = 0.245;
  const double T = 0.6;
  MultibodySpec ref = spec.multibody;
  ref.integrator.method = "cpodes";
  ref.integrator.accuracy = 1e-7;
  ref.servo.armature_model = "none";
  const std::vector<Sample> ref_none = Run(spec, ref, T);
  ref.servo.armature_model = "geared_rotor";
  const std::vector<Sample> ref_rotor = Run(spec, ref, T);
  // The armature matters: the two references differ by far more than the tolerances below.
  const Diff models = MaxDiff(ref_none, ref_rotor);
  INFO("none vs geared rotor: COM " << models.com_m << " m, joints " << models.joint_rad << " rad");
  CHECK(models.joint_rad > 0.005);

  auto run_si = [&](const char* armature, double h) {
    MultibodySpec si = spec.multibody;
    si.servo.armature_model = armature;
    si.integrator.method = "semi_implicit";
    si.integrator.step_s = h;
    return Run(spec, si, T);
  };
  SECTION("no armature: first-order convergence to CPodes") {
    double last = 0.0;
    for (double h : {4e-4, 2e-4, 1e-4}) {
      const Diff d = MaxDiff(run_si("none", h), ref_none);
      INFO("h " << h << ": COM " << d.com_m << " m, joints " << d.joint_rad << " rad, IMU " << d.accel_mps2);
      if (last > 0.0) CHECK(d.com_m < 0.6 * last);
      last = d.com_m;
      CHECK(d.com_m < 2.5e-4);
    }
    const Diff fine = MaxDiff(run_si("none", 1e-4), ref_none);
    CHECK(fine.com_m < 4e-5);
    CHECK(fine.joint_rad < 1.2e-4);
    CHECK(fine.accel_mps2 < 0.05);
  }
  SECTION("joint-space armature against the geared rotor, at the spec's step") {
    const Diff d = MaxDiff(run_si("joint_space", spec.multibody.integrator.step_s), ref_rotor);
    INFO("h " << spec.multibody.integrator.step_s << ": COM " << d.com_m << " m, attitude " << d.attitude_rad
              << " rad, joints " << d.joint_rad << " rad, IMU " << d.accel_mps2 << " m/s^2");
    CHECK(d.com_m < 4e-4);
    CHECK(d.attitude_rad < 2e-3);
    CHECK(d.joint_rad < 1.5e-3);
    CHECK(d.accel_mps2 < 1.5);
    const Diff fine = MaxDiff(run_si("joint_space", 1e-4), ref_rotor);
    CHECK(fine.com_m < 8e-5);
    CHECK(fine.joint_rad < 3e-4);
  }
}

TEST_CASE("gtx3 semi-implicit stepper's own mass matrix and contact Jacobians equal Simbody's", "[gtx3][integrator]") {
  const Gtx3RobotSpec spec = Spec();
  const Kinematics kin = SpecKinematics(spec);
  REQUIRE(spec.multibody.integrator.method == "semi_implicit");
  Multibody mb(kin, spec.multibody, spec.gravity_mps2);
  RandomStream rng(11, 0, "test/mass-matrix");
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q;
    for (int i = 0; i < kNumServos; ++i) q[i] = rng.Uniform(-0.8, 0.8);
    Iso3 X = Iso3::Identity();
    X.linear() = RotZ(rng.Uniform(-3, 3)) * RotY(rng.Uniform(-1, 1)) * RotX(rng.Uniform(-1, 1));
    X.translation() = V3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0, 1));
    mb.SetState(0.0, X, V3::Zero(), V3::Zero(), q, JointVector::Zero());
    const auto [dm, dj] = mb.JointSpaceModelMismatch();
    INFO("trial " << trial << ": mass matrix " << dm << ", Jacobian " << dj);
    CHECK(dm < 1e-12);
    CHECK(dj < 1e-12);
  }
}

// The stepper's own kinematics and generalized forces against Simbody's, at random states with
// velocities, every input set (servo targets off the posture, torque scale, push, model error,
// friction scale) and the feet pressed into the floor so that the contact law acts.
TEST_CASE("gtx3 semi-implicit stepper's own dynamics equal Simbody's", "[gtx3][integrator]") {
  const Gtx3RobotSpec spec = Spec();
  const Kinematics kin = SpecKinematics(spec);
  REQUIRE(spec.multibody.integrator.method == "semi_implicit");
  Multibody mb(kin, spec.multibody, spec.gravity_mps2);
  PatternGenerator pg(kin, spec);
  pg.Reset(Side::kRight, Vec2(0.0, 0.05), Vec2(0, 0), Vec2(0.0, 0.1));
  const JointVector q_stand = pg.PostureNow();
  RandomStream rng(12, 0, "test/own-dynamics");
  int with_contact = 0;
  for (int trial = 0; trial < 30; ++trial) {
    JointVector q = q_stand, qdot, target, scale;
    for (int i = 0; i < kNumServos; ++i) {
      q[i] += rng.Uniform(-0.2, 0.2);
      qdot[i] = rng.Uniform(-3, 3);
      target[i] = q[i] + rng.Uniform(-0.3, 0.3);
      scale[i] = rng.Uniform(0.5, 1.0);
    }
    Iso3 X = pg.torso_A();
    X.linear() = RotZ(rng.Uniform(-3, 3)) * RotY(rng.Uniform(-0.2, 0.2)) * RotX(rng.Uniform(-0.2, 0.2)) * X.linear();
    X.translation() += V3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-0.01, 0.005));
    const V3 w(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
    const V3 v(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-0.3, 0.3));
    mb.SetState(0.0, X, w, v, q, qdot);
    mb.SetServoTargets(target);
    mb.SetServoTorqueScale(scale);
    mb.SetPushForce(V3(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-10, 10)));
    mb.SetModelError(rng.Uniform(0, 0.3), V3(rng.Uniform(-0.05, 0.05), 0.0, 0.02), V3(0.005, -0.004, 0.003));
    mb.SetFrictionScale(rng.Uniform(0.5, 1.5));
    std::vector<SphereContact> contacts;
    mb.Contacts(&contacts);
    if (!contacts.empty()) ++with_contact;
    const DynamicsMismatch d = mb.OwnDynamicsMismatch();
    INFO("trial " << trial << ": contacts " << contacts.size() << ", f - c " << d.generalized_force << " of "
                  << d.generalized_force_scale << ", qdot " << d.qdot << ", pose " << d.pose << ", velocity "
                  << d.velocity << ", COM " << d.com << ", COM velocity " << d.com_velocity);
    CHECK(d.generalized_force_scale > 1.0);
    CHECK(d.generalized_force < 1e-12 * d.generalized_force_scale);
    CHECK(d.qdot < 1e-14);
    CHECK(d.pose < 1e-14);
    CHECK(d.velocity < 1e-13);
    CHECK(d.com < 1e-14);
    CHECK(d.com_velocity < 1e-14);
  }
  CHECK(with_contact > 10);
}

// A hard landing: the robot in its standing posture dropped flat onto the floor at 1 m/s. At the
// spec's 1 ms step the linearly implicit step misjudges the first contact step (a joint thrown
// to 16.8 rad/s, the robot bouncing 5.8 cm backwards within 0.1 s); with the velocity-change
// guard (integrator.max_velocity_change) the step is split and follows a 0.1 ms reference
// (measured: COM 1.5 mm apart at 0.1 s, largest joint speed 2.45 against 2.71 rad/s).
TEST_CASE("gtx3 semi-implicit stepper splits a step no servo or contact can take", "[gtx3][integrator]") {
  const Gtx3RobotSpec spec = Spec();
  const Kinematics kin = SpecKinematics(spec);
  PatternGenerator pg(kin, spec);
  pg.Reset(Side::kRight, Vec2(0.0, 0.05), Vec2(0, 0), Vec2(0.0, 0.1));
  const JointVector q_stand = pg.PostureNow();
  struct Result {
    double max_qdot{0.0};
    V3 com{V3::Zero()};
  };
  auto drop = [&](double guard, double h) {
    MultibodySpec ms = spec.multibody;
    ms.integrator.max_velocity_change = guard;
    ms.integrator.step_s = h;
    Multibody mb(kin, ms, spec.gravity_mps2);
    Iso3 X = pg.torso_A();
    X.translation() += V3(0, 0, 0.01);
    mb.SetState(0.0, X, V3::Zero(), V3(0.0, 0.0, -1.0), q_stand, JointVector::Zero());
    Result r;
    for (int k = 1; k <= 100; ++k) {
      REQUIRE(mb.StepTo(0.001 * k) == SolverStatus::kOk);
      r.max_qdot = std::max(r.max_qdot, mb.qdot().cwiseAbs().maxCoeff());
    }
    r.com = mb.Com();
    return r;
  };
  const Result ref = drop(1e9, 1e-4);
  const Result guarded = drop(spec.multibody.integrator.max_velocity_change, spec.multibody.integrator.step_s);
  const Result unguarded = drop(1e9, spec.multibody.integrator.step_s);
  INFO("max |qdot| ref " << ref.max_qdot << ", guarded " << guarded.max_qdot << ", unguarded " << unguarded.max_qdot
                         << "; COM at 0.1 s apart from the reference: guarded " << (guarded.com - ref.com).norm()
                         << " m, unguarded " << (unguarded.com - ref.com).norm() << " m");
  CHECK((unguarded.com - ref.com).norm() > 0.02);  // the failure the guard exists for
  CHECK((guarded.com - ref.com).norm() < 0.003);
  CHECK(guarded.max_qdot < 1.2 * ref.max_qdot);
}
