// The GTX-III model: URDF → Simbody mass properties, FK/IK consistency, momentum oracle.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/random.h"
#include "core/robot_spec.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/multibody.h"

using namespace gaitproof;
using namespace gaitproof::gtx3;

namespace {
Gtx3RobotSpec Spec() { return LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml"); }
Kinematics Kin(const Gtx3RobotSpec& spec) {
  return Kinematics(LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf),
                    spec.multibody.names, spec.multibody.pattern.knee_min_rad);
}
Iso3 Translation(double x, double y, double z) {
  Iso3 X = Iso3::Identity();
  X.translation() = V3(x, y, z);
  return X;
}
}  // namespace

TEST_CASE("gtx3 URDF in Simbody: total mass 4.8 kg and upright COM 0.256 m above the sole", "[gtx3][model]") {
  const Gtx3RobotSpec spec = Spec();
  const Kinematics kin = Kin(spec);
  Multibody mb(kin, spec.multibody, spec.gravity_mps2);
  // Straight legs, soles on z = 0: the pelvis sits at ankle height + thigh + shank + hip-yaw offset.
  const JointVector q = JointVector::Zero();
  const Iso3 X_foot = kin.FootPose(Side::kRight, Iso3::Identity(), q);
  const double pelvis_z = kin.ankle_height_m() - X_foot.translation().z();
  mb.SetState(0.0, Translation(0, 0, pelvis_z), V3::Zero(), V3::Zero(), q, JointVector::Zero());
  const double mass = mb.TotalMass();
  const V3 com = mb.Com();
  INFO("mass " << mass << " kg, COM " << com.transpose() << ", pelvis " << pelvis_z);
  CHECK(std::abs(mass - spec.mass_kg) < 0.005 * spec.mass_kg);
  CHECK(std::abs(com.z() - spec.com_height_m) < 0.002);
  CHECK(std::abs(com.y()) < 1e-9);
  // The robot's own kinematic model agrees with Simbody.
  CHECK((kin.Com(Translation(0, 0, pelvis_z), q) - com).norm() < 1e-9);
}

TEST_CASE("gtx3 leg IK and FK round trip, and FK matches Simbody", "[gtx3][model]") {
  const Gtx3RobotSpec spec = Spec();
  const Kinematics kin = Kin(spec);
  Multibody mb(kin, spec.multibody, spec.gravity_mps2);
  RandomStream rng(7, 0, "test/ik");
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q;
    for (Side s : {Side::kRight, Side::kLeft}) {
      const double m = s == Side::kRight ? -1.0 : 1.0;  // roll limits mirror
      q[ServoIndex(s, 0)] = rng.Uniform(-0.6, 0.6);
      q[ServoIndex(s, 1)] = m * rng.Uniform(-0.35, 0.6);
      q[ServoIndex(s, 2)] = rng.Uniform(-1.2, 0.4);
      // The analytic IK assumes the hip lies above the ankle in the ankle-pitch frame
      // (|knee/2 + ankle pitch| < π/2), true of every standing or walking posture.
      q[ServoIndex(s, 3)] = rng.Uniform(0.2, 1.8);
      q[ServoIndex(s, 4)] = std::clamp(-0.5 * q[ServoIndex(s, 3)] + rng.Uniform(-0.8, 0.8), -1.0, 1.0);
      q[ServoIndex(s, 5)] = rng.Uniform(-0.5, 0.5);
    }
    Iso3 X_T = Translation(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(0.1, 0.3));
    X_T.linear() = RotZ(rng.Uniform(-1, 1)) * RotY(rng.Uniform(-0.3, 0.3)) * RotX(rng.Uniform(-0.3, 0.3));
    JointVector q_ik = JointVector::Zero();
    bool sat = false;
    for (Side s : {Side::kRight, Side::kLeft}) sat |= kin.LegIk(s, X_T, kin.FootPose(s, X_T, q), &q_ik);
    INFO("q " << q.transpose() << "\nik " << q_ik.transpose());
    REQUIRE_FALSE(sat);
    CHECK((q_ik - q).cwiseAbs().maxCoeff() < 1e-9);
    for (Side s : {Side::kRight, Side::kLeft}) {
      const Iso3 a = kin.FootPose(s, X_T, q), b = kin.FootPose(s, X_T, q_ik);
      CHECK((a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-9);
    }
    if (trial < 5) {
      mb.SetState(0.0, X_T, V3::Zero(), V3::Zero(), q, JointVector::Zero());
      for (Side s : {Side::kRight, Side::kLeft}) {
        const Iso3 a = kin.FootPose(s, X_T, q), b = mb.LinkPose(kin.foot_link(s));
        CHECK((a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-12);
      }
      CHECK((kin.Com(X_T, q) - mb.Com()).norm() < 1e-12);
    }
    ++checked;
  }
  CHECK(checked == 200);
}

TEST_CASE("gtx3 free-floating impulse changes linear momentum by J", "[gtx3][model]") {
  const Gtx3RobotSpec spec = Spec();
  const Kinematics kin = Kin(spec);
  // The oracle checks the model's force application, so integrate it tightly (the default
  // accuracy is tuned for walking, not for a 1e-4 momentum balance).
  MultibodySpec ms = spec.multibody;
  ms.integrator.accuracy = 1e-7;
  Multibody mb(kin, ms, 0.0);  // no gravity; 1 m up, so no contact
  JointVector q = JointVector::Zero();
  q[ServoIndex(Side::kRight, 3)] = q[ServoIndex(Side::kLeft, 3)] = 0.5;
  mb.SetState(0.0, Translation(0, 0, 1.0), V3::Zero(), V3::Zero(), q, JointVector::Zero());
  const double m = mb.TotalMass();
  const V3 p0 = m * mb.ComVelocity();
  const V3 force_W(6.0, -4.0, 3.0);
  const double duration_s = 0.1;
  const SolverStatus st = mb.StepTo(0.05);
  INFO(mb.last_error());
  REQUIRE(st == SolverStatus::kOk);
  mb.SetPushForce(force_W);
  REQUIRE(mb.StepTo(0.05 + duration_s) == SolverStatus::kOk);
  mb.SetPushForce(V3::Zero());
  REQUIRE(mb.StepTo(0.3) == SolverStatus::kOk);
  const V3 dp = m * mb.ComVelocity() - p0;
  const V3 J = force_W * duration_s;
  INFO("dp " << dp.transpose() << " J " << J.transpose());
  CHECK((dp - J).norm() < 1e-4 * J.norm());
}
