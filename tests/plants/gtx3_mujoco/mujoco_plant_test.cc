// The GTX-III plant on MuJoCo (plant gtx3_mujoco): the model MuJoCo builds from the URDF, the
// contact mapping, standing, walking, a push, determinism and the fault channels, with the
// robot software of plants/gtx3 unchanged.
#include <catch2/catch.hpp>
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "control/controller.h"
#include "core/error.h"
#include "core/random.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/pattern_generator.h"
#include "plants/gtx3/robot_model.h"
#include "plants/gtx3/walk_util.h"
#include "plants/gtx3_mujoco/mujoco_physics.h"

using namespace gaitproof;
using namespace gaitproof::gtx3;

namespace {

std::string UrdfPath(const Gtx3RobotSpec& spec) { return std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf; }

Kinematics MakeKinematics(const Gtx3RobotSpec& spec) {
  return Kinematics(LoadRobotModel(UrdfPath(spec)), spec.multibody.names, spec.multibody.pattern.knee_min_rad);
}

std::unique_ptr<Plant> MujocoPlant(const Gtx3RobotSpec& spec) { return MakeGtx3MujocoPlant(spec, GAITPROOF_SOURCE_DIR); }

/// Standing on both feet, COM midway, the physics alone (no robot software), for `t_s`.
struct Standing {
  Gtx3RobotSpec spec{gtx3_test::Spec()};
  Kinematics kin{MakeKinematics(spec)};
  std::unique_ptr<Physics> physics{MakeMujocoPhysics(kin, spec, UrdfPath(spec))};
  Standing() {
    PatternGenerator pg(kin, spec);
    pg.Reset(Side::kRight, Vec2(0.0, 0.05), Vec2(0, 0), Vec2(0.0, 0.1));
    physics->SetState(0.0, pg.torso_A(), V3::Zero(), V3::Zero(), pg.PostureNow(), JointVector::Zero());
    physics->SetServoTargets(pg.PostureNow());
  }
};

}  // namespace

TEST_CASE("gtx3_mujoco model: the URDF's mass, 18 degrees of freedom, the contact mapping", "[gtx3_mujoco]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const Kinematics kin = MakeKinematics(spec);
  auto physics = MakeMujocoPhysics(kin, spec, UrdfPath(spec));
  CHECK(physics->TotalMass() == Approx(kin.model().TotalMass()).epsilon(1e-9));
  const MujocoContactMapping c = MapContact(spec, kin.model().TotalMass(), 0.005);
  INFO("load " << c.sphere_load_N << " N, depth " << c.static_depth_m << " m, k " << c.stiffness_N_per_m
               << " N/m, omega " << c.natural_frequency_radps << " rad/s, zeta " << c.damping_ratio << ", tau "
               << c.timeconst_s << " s");
  // (4/3)·E·sqrt(R)·x^1.5 carries the load at the mapped depth.
  CHECK((4.0 / 3.0) * spec.multibody.contact.stiffness_Pa * std::sqrt(0.005) * std::pow(c.static_depth_m, 1.5) ==
        Approx(c.sphere_load_N));
  // MuJoCo clamps a time constant under two steps (mjENBL_REFSAFE): the mapping must stay above.
  CHECK(c.timeconst_s > 2.0 * spec.multibody.integrator.step_s);
  CHECK(c.damping_ratio > 0.0);
  CHECK(c.mujoco_static_depth_m < c.static_depth_m);
}

// MuJoCo's URDF importer has had defects in inertial handling (rotated inertial origins lost,
// inertia summed in the wrong frame when fusing static bodies; docs/plants.md §3.1): every
// moving body must carry the plant model's mass, COM and principal inertias.
TEST_CASE("gtx3_mujoco model: every body has the plant model's mass, COM and inertia", "[gtx3_mujoco]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const Kinematics kin = MakeKinematics(spec);
  const std::string xml = MujocoModelXml(spec, kin, UrdfPath(spec));
  std::string tmp = (std::filesystem::temp_directory_path() / "gaitproof_mujoco_test_XXXXXX").string();
  const int fd = mkstemp(tmp.data());
  REQUIRE(fd >= 0);
  REQUIRE(write(fd, xml.data(), xml.size()) == static_cast<ssize_t>(xml.size()));
  close(fd);
  char err[1000] = "";
  mjModel* m = mj_loadXML(tmp.c_str(), nullptr, err, sizeof err);
  std::filesystem::remove(tmp);
  INFO(err);
  REQUIRE(m != nullptr);
  CHECK(m->nv == 18);
  CHECK(m->nbody - 1 == static_cast<int>(kin.model().links.size()));
  for (const ModelLink& L : kin.model().links) {
    INFO(L.name);
    const int b = mj_name2id(m, mjOBJ_BODY, L.name.c_str());
    REQUIRE(b > 0);
    CHECK(m->body_mass[b] == Approx(L.mass_kg).epsilon(1e-9));
    for (int k = 0; k < 3; ++k) CHECK(m->body_ipos[3 * b + k] == Approx(L.com_L[k]).margin(1e-9));
    Eigen::Vector3d ours = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(L.inertia_com_L).eigenvalues();
    Eigen::Vector3d theirs(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    std::sort(theirs.data(), theirs.data() + 3);
    for (int k = 0; k < 3; ++k) CHECK(theirs[k] == Approx(ours[k]).epsilon(1e-6));
  }
  mj_deleteModel(m);
}

TEST_CASE("gtx3_mujoco a URDF MuJoCo cannot load is an InputError naming it", "[gtx3_mujoco]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const Kinematics kin = MakeKinematics(spec);
  CHECK_THROWS_AS(MakeMujocoPhysics(kin, spec, "/nonexistent/gtx3.urdf"), InputError);
}

TEST_CASE("gtx3_mujoco stands: the feet carry the weight, the COM stays, the IMU reads gravity", "[gtx3_mujoco]") {
  Standing s;
  REQUIRE(s.physics->StepTo(0.5, 0.5) == SolverStatus::kOk);
  const V3 c0 = s.physics->Com();
  double drift = 0.0;
  for (int k = 1; k <= 250; ++k) {
    REQUIRE(s.physics->StepTo(0.5 + 0.008 * k, 0.5 + 0.008 * k) == SolverStatus::kOk);
    drift = std::max(drift, (s.physics->Com() - c0).head<2>().norm());
  }
  std::vector<SphereContact> contacts;
  s.physics->Contacts(&contacts);
  double fz_feet = 0.0, fz_other = 0.0;
  for (const SphereContact& c : contacts) (c.foot >= 0 ? fz_feet : fz_other) += c.force_W.z();
  const double weight = s.physics->TotalMass() * s.spec.gravity_mps2;
  const ImuIdeal imu = s.physics->Imu();
  // Each sole sphere's penetration: MuJoCo's soft contact sinks (1 − d)·g/ω² (docs/plants.md
  // §3.2), far less than the spec's Hertz law.
  double depth_max = 0.0;
  for (Side side : {Side::kRight, Side::kLeft}) {
    const int link = s.kin.foot_link(side);
    const Iso3 X = s.physics->LinkPose(link);
    for (const ContactSphere& c : s.kin.model().links[static_cast<std::size_t>(link)].spheres)
      depth_max = std::max(depth_max, c.radius_m - (X * c.centre_L).z());
  }
  const MujocoContactMapping map = MapContact(s.spec, s.kin.model().TotalMass(), 0.005);
  INFO("COM " << c0.transpose() << ", drift " << drift << " m, feet " << fz_feet << " N of " << weight << " N, "
              << contacts.size() << " contacts, specific force " << imu.specific_force_mps2.transpose()
              << ", deepest sole sphere " << depth_max << " m (mapping " << map.mujoco_static_depth_m << " m)");
  CHECK(depth_max > 0.0);
  CHECK(depth_max < 0.25 * map.static_depth_m);
  CHECK(drift < 0.005);
  CHECK(c0.z() > 0.2);
  CHECK(fz_feet == Approx(weight).epsilon(0.05));
  CHECK(fz_other == 0.0);
  CHECK(contacts.size() == 8);
  CHECK(imu.specific_force_mps2.norm() == Approx(s.spec.gravity_mps2).epsilon(0.02));
  CHECK(imu.gyro_radps.norm() < 0.01);
}

TEST_CASE("gtx3_mujoco walks forward 5 s with the unchanged controller without falling", "[gtx3_mujoco]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  auto plant = MujocoPlant(spec);
  CHECK(plant->Name() == "gtx3_mujoco");
  VelocityCommand v;
  v.vx_mps = 0.0625;
  const gtx3_test::WalkResult r = gtx3_test::Walk(v, 5.0, 1.6, plant.get());
  INFO("fell " << r.fell << " at " << r.t_fall_s << " s, steps " << r.step_times_s.size() << ", COM moved "
               << (r.com_end_W - r.com_start_W).transpose() << " in " << r.t_measured_s << " s");
  REQUIRE_FALSE(r.fell);
  REQUIRE(r.t_measured_s > 0.0);
  CHECK((r.com_end_W - r.com_start_W).x() / r.t_measured_s > 0.5 * v.vx_mps);
}

TEST_CASE("gtx3_mujoco a push moves the robot, and two runs are identical", "[gtx3_mujoco]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  auto run = [&](double push_N) {
    auto plant = MujocoPlant(spec);
    ControllerOptions opt;
    auto ctrl = MakeController(opt, spec);
    const VelocityCommand v;
    plant->Reset(ctrl->NominalStart(v), RandomStream(3, 0, "plant"));
    Push p;
    p.t_start_s = 0.5;
    p.duration_s = 0.1;
    p.force_W = Vec3(push_N, 0.0, 0.0);
    plant->AddPush(p);
    Feedback fb = plant->GetFeedback();
    ctrl->Reset(fb, v);
    for (int k = 0; k < 125; ++k) {
      plant->Advance(ctrl->Update(fb, v), opt.period_s);
      fb = plant->GetFeedback();
    }
    return plant->GetTruth();
  };
  const Truth a = run(0.0), b = run(15.0), b2 = run(15.0);
  INFO("COM x " << a.com_W.x() << " unpushed, " << b.com_W.x() << " pushed");
  REQUIRE(a.solver == SolverStatus::kOk);
  REQUIRE(b.solver == SolverStatus::kOk);
  CHECK(b.com_W.x() - a.com_W.x() > 0.005);
  CHECK(b.com_W == b2.com_W);
  CHECK(b.com_vel_W == b2.com_vel_W);
  CHECK(b.zmp_W == b2.zmp_W);
  CHECK(b.step_count == b2.step_count);
}

TEST_CASE("gtx3_mujoco faults: the gtx3 channels, with evidence, others refused", "[gtx3_mujoco]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  auto plant = MujocoPlant(spec);
  auto reference = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  CHECK(plant->FaultChannels() == reference->FaultChannels());
  plant->Reset(InitialState{}, RandomStream(5, 0, "plant"));
  CHECK_THROWS_AS(plant->AddChannelFault({"imu.magnetometer", "bias", {1.0}, 0.0, 1.0}), InputError);
  plant->AddChannelFault({"imu.gyro", "bias", {0.01, 0.0, 0.0}, 0.1, 1.0});
  plant->AddChannelFault({"servo.r_knee", "delay", {0.016}, 0.05, 1.0});
  plant->AddChannelFault({"model.mass", "bias", {0.3}, 0.0, 1.0});
  plant->AddChannelFault({"ground.friction", "scale", {0.5}, 0.2, 1.0});
  StepCommand cmd;
  cmd.support = Side::kRight;
  cmd.time_to_touchdown_s = 0.8;
  cmd.step_A = Vec2(0.0, 0.1);
  for (int k = 0; k < 50; ++k) plant->Advance(cmd, 0.008);
  REQUIRE(plant->GetTruth().solver == SolverStatus::kOk);
  const auto ev = plant->Evidence();
  REQUIRE(ev.size() == 4);
  for (const FaultEvidence& e : ev) CHECK(e.t_active_s);
  CHECK(ev[0].max_abs_effect == Approx(0.01).margin(1e-9));
  CHECK(ev[2].max_abs_effect == Approx(0.3));
}

TEST_CASE("gtx3_mujoco the friction scale and the model mass act on the physics", "[gtx3_mujoco]") {
  // A torso load moves the feet's vertical force by its weight; zero friction lets a sideways
  // push slide the standing robot further than full friction does.
  Standing s;
  REQUIRE(s.physics->StepTo(0.3, 0.3) == SolverStatus::kOk);
  auto fz = [&]() {
    std::vector<SphereContact> contacts;
    s.physics->Contacts(&contacts);
    double f = 0.0;
    for (const SphereContact& c : contacts) f += c.force_W.z();
    return f;
  };
  const double f0 = fz();
  s.physics->SetModelError(0.5, V3(0.0, 0.0, 0.05), V3::Zero());
  REQUIRE(s.physics->StepTo(0.8, 0.8) == SolverStatus::kOk);
  CHECK(fz() - f0 == Approx(0.5 * s.spec.gravity_mps2).epsilon(0.05));
  auto slide = [](double friction_scale) {
    Standing t;
    t.physics->SetFrictionScale(friction_scale);
    REQUIRE(t.physics->StepTo(0.3, 0.3) == SolverStatus::kOk);
    const V3 c0 = t.physics->Com();
    t.physics->SetPushForce(V3(0.0, 8.0, 0.0));
    REQUIRE(t.physics->StepTo(0.6, 0.6) == SolverStatus::kOk);
    return (t.physics->Com() - c0).y();
  };
  const double full = slide(1.0), none = slide(0.0);
  INFO("sideways COM travel " << full << " m with friction, " << none << " m without");
  CHECK(none > full + 0.01);
}
