// The GTX-III plant: standing, estimator against truth, falls, faults, walking with the
// unchanged controller.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "control/controller.h"
#include "core/random.h"
#include "plants/gtx3/multibody.h"
#include "plants/gtx3/pattern_generator.h"
#include "walk_util.h"

using namespace gaitproof;
using namespace gaitproof::gtx3;

namespace {
/// A fixed command: pivot at `pivot_A`, swing foot to (0, 0.1) in 0.8 s (balance on one leg).
StepCommand OneLegCommand(const Vec2& pivot_A) {
  StepCommand cmd;
  cmd.support = Side::kRight;
  cmd.zmp_A = pivot_A;
  cmd.time_to_touchdown_s = 0.8;
  cmd.step_A = Vec2(0.0, 0.1);
  return cmd;
}

/// The unchanged controller walking forward at 0.0625 m/s on a plant made from `spec`.
struct ForwardWalk {
  std::unique_ptr<Plant> plant;
  ControllerOptions opt;
  std::unique_ptr<Controller> ctrl;
  VelocityCommand v;
  Feedback fb;
  /// `setup` runs after the plant's Reset (faults, pushes), before the controller's.
  template <class Setup>
  ForwardWalk(const Gtx3RobotSpec& spec, std::uint64_t seed, Setup setup)
      : plant(MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR)), ctrl(MakeController(opt, spec)) {
    v.vx_mps = 0.0625;
    plant->Reset(ctrl->NominalStart(v), RandomStream(seed, 0, "plant"));
    setup(*plant);
    fb = plant->GetFeedback();
    ctrl->Reset(fb, v);
  }
  ForwardWalk(const Gtx3RobotSpec& spec, std::uint64_t seed) : ForwardWalk(spec, seed, [](Plant&) {}) {}
  const Truth& Tick() {
    plant->Advance(ctrl->Update(fb, v), opt.period_s);
    fb = plant->GetFeedback();
    return plant->GetTruth();
  }
};
}  // namespace

TEST_CASE("gtx3 standing still 10 s drifts the COM less than 5 mm", "[gtx3][plant]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const Kinematics kin(LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf),
                       spec.multibody.names, spec.multibody.pattern.knee_min_rad);
  PatternGenerator pg(kin, spec);
  pg.Reset(Side::kRight, Vec2(0.0, 0.05), Vec2(0, 0), Vec2(0.0, 0.1));  // double support, COM midway
  const JointVector q = pg.PostureNow();
  Multibody mb(kin, spec.multibody, spec.gravity_mps2);
  mb.SetState(0.0, pg.torso_A(), V3::Zero(), V3::Zero(), q, JointVector::Zero());
  REQUIRE(mb.StepTo(0.5) == SolverStatus::kOk);  // settle onto the compliant contact
  const V3 c0 = mb.Com();
  double max_drift = 0.0;
  for (int k = 1; k <= 1250; ++k) {
    REQUIRE(mb.StepTo(0.5 + 0.008 * k) == SolverStatus::kOk);
    max_drift = std::max(max_drift, (mb.Com() - c0).head<2>().norm());
  }
  INFO("COM at settle " << c0.transpose() << ", max horizontal drift " << max_drift << " m");
  CHECK(max_drift < 0.005);
  CHECK(c0.z() > 0.2);
}

// The estimator against Truth while the unchanged controller walks forward, the IMU without
// noise and bias, after the first two steps (docs/plants.md §2.7 budgets about 4 mm for the
// COM in the support frame). Known miss, kept visible: max 5.1 mm, RMS 2.2 mm (6.5 / 4.1 mm in
// the earlier 0.245 m posture with the 12.5 ms command preview); largest around the exchanges,
// where the stance foot is not flat (the design's foot-flat assumption).
TEST_CASE("gtx3 estimator fed noise-free sensors matches truth while walking", "[gtx3][plant][!mayfail]") {
  Gtx3RobotSpec spec = gtx3_test::Spec();
  ImuSpec& imu = spec.multibody.imu;
  imu.gyro_noise_density_radps_per_sqrtHz = imu.accel_noise_density_mps2_per_sqrtHz = 0.0;
  imu.gyro_bias_sigma_radps = imu.accel_bias_sigma_mps2 = 0.0;
  imu.gyro_bias_walk_radps_per_sqrts = imu.accel_bias_walk_mps2_per_sqrts = 0.0;
  spec.multibody.estimator.preview_s = 0.0;
  ForwardWalk w(spec, 3);
  double max_err = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 800; ++k) {  // 6.4 s
    const Truth& tr = w.Tick();
    REQUIRE(tr.solver == SolverStatus::kOk);
    REQUIRE(tr.tilt_rad < 0.5);
    Gtx3Internals in;
    REQUIRE(ReadGtx3Internals(*w.plant, &in));
    const Vec2 c_true_A = tr.feet[static_cast<std::size_t>(FootIndex(w.fb.support))].pose.ToLocal(tr.com_W.head<2>());
    if (tr.t_s < 1.6) continue;  // the start-up steps
    const double e = (in.est_com_A - c_true_A).norm();
    max_err = std::max(max_err, e);
    sum_sq += e * e;
    ++n;
  }
  INFO("|estimated − true COM| in {A}: max " << max_err << " m, RMS " << std::sqrt(sum_sq / n) << " m");
  CHECK(max_err < 0.004);  // the 4 mm budget (docs/plants.md §2.7)
}

// The heading estimate (support sole yaw in {W}) against Truth with a gyro bias of 0.02 rad/s
// about the vertical, more than twice the spec's 1-sigma per-episode bias: uncorrected, the
// attitude filter's yaw drifts 0.2 rad in the 10 s walk; the drift rate measured over loaded
// single support must take it out.
TEST_CASE("gtx3 heading estimate takes the gyro's yaw drift out while walking", "[gtx3][plant]") {
  Gtx3RobotSpec spec = gtx3_test::Spec();
  spec.multibody.imu.gyro_bias_sigma_radps = 0.0;
  const double bias = 0.02;
  ForwardWalk w(spec, 3, [&](Plant& p) { p.AddChannelFault({"imu.gyro", "bias", {0.0, 0.0, bias}, 0.0, 100.0}); });
  Gtx3Internals in;
  double max_err = 0.0, max_raw_err = 0.0;
  for (int k = 0; k < 1250; ++k) {  // 10 s
    const Truth& tr = w.Tick();
    REQUIRE(tr.solver == SolverStatus::kOk);
    REQUIRE(tr.tilt_rad < 0.5);
    REQUIRE(ReadGtx3Internals(*w.plant, &in));
    if (!in.heading_ready) continue;
    const double yaw_true = in.foot_yaw_W[static_cast<std::size_t>(FootIndex(w.fb.support))];
    max_err = std::max(max_err, std::abs(std::remainder(in.heading_est_rad - yaw_true, 2.0 * M_PI)));
    const double raw = in.heading_est_rad + in.heading_drift_radps * tr.t_s;
    max_raw_err = std::max(max_raw_err, std::abs(std::remainder(raw - yaw_true, 2.0 * M_PI)));
  }
  INFO("drift rate " << in.heading_drift_radps << " rad/s; |heading error| max " << max_err
                     << " rad corrected, " << max_raw_err << " rad uncorrected");
  REQUIRE(in.heading_ready);
  CHECK(in.heading_drift_radps == Approx(bias).margin(0.1 * bias));
  CHECK(max_raw_err > 0.15);  // the drift is there ...
  CHECK(max_err < 0.02);      // ... and taken out
}

TEST_CASE("gtx3 hard push ends in a detected fall on the floor, not through it", "[gtx3][plant]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  auto plant = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  InitialState init;
  plant->Reset(init, RandomStream(4, 0, "plant"));
  Push push;
  push.t_start_s = 0.3;
  push.duration_s = 0.1;
  push.force_W = Vec3(0.0, 60.0, 0.0);
  plant->AddPush(push);
  bool fell = false, torso_down = false;
  double min_com_z = 1.0;
  for (int k = 0; k < 375; ++k) {
    plant->Advance(OneLegCommand(Vec2(0, 0)), 0.008);
    const Truth& tr = plant->GetTruth();
    REQUIRE(tr.solver == SolverStatus::kOk);
    fell |= tr.tilt_rad > 0.785;
    torso_down |= tr.non_foot_contact;
    min_com_z = std::min(min_com_z, tr.com_height_m);
  }
  INFO("min COM height " << min_com_z);
  CHECK(fell);
  CHECK(torso_down);
  CHECK(min_com_z > 0.03);  // lying on the floor: contact spheres carry it
}

TEST_CASE("gtx3 faults: declared channels accepted with evidence, others refused", "[gtx3][plant]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  auto plant = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  plant->Reset(InitialState{}, RandomStream(5, 0, "plant"));
  const auto ch = plant->FaultChannels();
  CHECK(std::find(ch.begin(), ch.end(), "servo.r_knee") != ch.end());
  CHECK(std::find(ch.begin(), ch.end(), "push.com") != ch.end());
  CHECK_THROWS_AS(plant->AddChannelFault({"imu.magnetometer", "bias", {1.0}, 0.0, 1.0}), InputError);
  CHECK_THROWS_AS(plant->AddChannelFault({"imu.gyro", "stuck", {1.0}, 0.0, 1.0}), InputError);
  CHECK_THROWS_AS(plant->AddChannelFault({"imu.gyro", "bias", {1.0}, 0.0, 1.0}), InputError);
  plant->AddChannelFault({"imu.gyro", "bias", {0.01, 0.0, 0.0}, 0.1, 1.0});
  plant->AddChannelFault({"servo.r_knee", "delay", {0.016}, 0.05, 1.0});
  plant->AddChannelFault({"model.mass", "bias", {0.3}, 0.0, 1.0});
  plant->AddChannelFault({"ground.friction", "scale", {0.5}, 0.2, 1.0});
  plant->AddChannelFault({"imu.accel", "noise", {3.0}, 2.0, 3.0});  // after the run: no evidence
  for (int k = 0; k < 50; ++k) plant->Advance(OneLegCommand(Vec2(0, 0)), 0.008);
  const auto ev = plant->Evidence();
  REQUIRE(ev.size() == 5);
  REQUIRE(ev[0].t_active_s);
  CHECK(*ev[0].t_active_s == Approx(0.1).margin(0.003));
  CHECK(ev[0].max_abs_effect == Approx(0.01).margin(1e-9));
  REQUIRE(ev[1].t_active_s);
  CHECK(ev[1].max_abs_effect > 0.0);
  REQUIRE(ev[2].t_active_s);
  CHECK(ev[2].max_abs_effect == Approx(0.3));
  REQUIRE(ev[3].t_active_s);
  CHECK(*ev[3].t_active_s == Approx(0.2).margin(1e-6));
  CHECK_FALSE(ev[4].t_active_s);
}

namespace {
void CheckWalk(const VelocityCommand& v, double duration_s, double settle_s, bool check_step_time = true) {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const gtx3_test::WalkResult r = gtx3_test::Walk(v, duration_s, settle_s);
  INFO("fell " << r.fell << " at " << r.t_fall_s << " s; heading change " << r.yaw_end_rad - r.yaw_start_rad
               << " rad; steps " << r.step_times_s.size() << " mean step "
               << r.mean_step_time_s << " s; min COP margin " << r.min_cop_margin_m << " m over " << r.cop_samples
               << " samples");
  REQUIRE_FALSE(r.fell);
  CHECK(r.min_cop_margin_m > -1e-3);
  REQUIRE(r.step_times_s.size() >= 2);
  if (check_step_time) CHECK(std::abs(r.mean_step_time_s - spec.gait.step_time_s) < 0.1 * spec.gait.step_time_s);
  const Vec3 d = r.com_end_W - r.com_start_W;
  const double T = r.t_measured_s;
  REQUIRE(T > 0.0);
  if (v.vx_mps != 0.0) CHECK(std::abs(d.x() / T - v.vx_mps) < 0.25 * std::abs(v.vx_mps));
  if (v.vy_mps != 0.0) CHECK(std::abs(d.y() / T - v.vy_mps) < 0.25 * std::abs(v.vy_mps));
  if (v.vyaw_radps != 0.0)
    CHECK(std::abs((r.yaw_end_rad - r.yaw_start_rad) / T - v.vyaw_radps) < 0.25 * std::abs(v.vyaw_radps));
  else
    CHECK(std::abs(r.yaw_end_rad - r.yaw_start_rad) < 0.1);  // heading drift (the feet's mean yaw)
}
}  // namespace

// Walking without pushes for 20 s, one episode each (the campaigns gait_*_gtx3.yaml run 20).
TEST_CASE("gtx3 walks forward at 0.0625 m/s for 20 s", "[gtx3][walk]") {
  VelocityCommand v;
  v.vx_mps = 0.0625;
  CheckWalk(v, 20.0, 1.6);
}
TEST_CASE("gtx3 walks laterally for 20 s", "[gtx3][walk]") {
  VelocityCommand v;
  v.vy_mps = 0.028;
  CheckWalk(v, 20.0, 1.6);
}
// Known miss, kept visible: the world-frame forward speed (here +35 % of the command; y within
// 25 %), and the COP 1.4 mm outside the sole rectangle once (a contact sphere's bottom off a
// tilted sole).
// Part of it is Eq. (2) itself: with v_y != 0 the half step time tau(zeta) grows and s_x grows
// with sinh(C tau): on the exact LIPM the same command walks 0.061 m/s forward (+21 %) and
// 0.017 m/s sideways (-15 %). The heading holds (0.02 rad here).
TEST_CASE("gtx3 walks diagonally for 20 s", "[gtx3][walk][!mayfail]") {
  VelocityCommand v;
  v.vx_mps = 0.05;
  v.vy_mps = 0.02;
  CheckWalk(v, 20.0, 1.6);
}
// Through 90 degrees in 10 s.
TEST_CASE("gtx3 turns in place through 90 degrees", "[gtx3][walk]") {
  VelocityCommand v;
  v.vyaw_radps = 0.1571;
  CheckWalk(v, 10.0, 1.6, /*check_step_time=*/false);
}
// Known miss, kept visible: in the walking posture (pattern COM height 0.225 m) the controller
// cuts every right-support step of the turn short (0.4-0.66 s against 0.77 s for the left:
// the COM enters it with 0.19 m/s of lateral speed instead of 0.35 and turns back before the
// ankle); here the mean step is 0.68 s. Over gait_turn_gtx3.yaml (100 episodes, seeds 2025, 7,
// 11) 72-77 episodes have a mean step under 0.72 s, against 28-30 in the 0.245 m posture;
// falls (0) and the yaw rate (+12 to +13 %) are the same in both postures.
TEST_CASE("gtx3 turns in place with the nominal step time", "[gtx3][walk][!mayfail]") {
  VelocityCommand v;
  v.vyaw_radps = 0.1571;
  CheckWalk(v, 10.0, 1.6);
}
