// The GTX-III plant: standing, estimator against truth, falls, faults, walking with the
// unchanged controller.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "control/controller.h"
#include "control/nominal_gait.h"
#include "core/random.h"
#include "plants/gtx3/estimator.h"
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
// COM in the support frame): max 1.4 mm, RMS 0.8 mm. Without the accelerometer compensation
// (estimator.accel_compensation_gain 0) the walking accelerations tilt the attitude filter and
// the same walk gives 8.4 / 3.6 mm.
TEST_CASE("gtx3 estimator fed noise-free sensors matches truth while walking", "[gtx3][plant]") {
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

// The heading's drift rate is measured while the loaded sole cannot turn; a sole that does
// turn there (the robot spinning on a corner: 0.4-0.6 rad in 0.1 s was seen in walking) is a
// real turn, not drift. Fed the IMU of a robot on one leg, swing foot up, with a gyro bias of
// 0.02 rad/s: a still window, then a window in which the robot really turns 0.3 rad. The turn
// must stay in the heading, the bias must still be measured; counting the turning window as
// drift would give a rate of about 0.2 rad/s and a heading near 0.
TEST_CASE("gtx3 heading estimate keeps a real turn of the support sole out of the drift", "[gtx3][plant]") {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const Kinematics kin(LoadRobotModel(std::string(GAITPROOF_SOURCE_DIR) + "/" + spec.multibody.urdf),
                       spec.multibody.names, spec.multibody.pattern.knee_min_rad);
  PatternGenerator pg(kin, spec);
  pg.Reset(Side::kRight, Vec2(0.0, 0.0), Vec2(0, 0), Vec2(0.0, 0.1));
  JointVector q = pg.PostureNow();
  for (int k = 0; k < 50; ++k) q = pg.Tick(OneLegCommand(Vec2(0, 0)), 0.008);  // mid-swing
  const Mat3 R0 = pg.torso_A().linear();
  Estimator est(kin, spec);
  est.Reset(R0, Side::kRight, q, Vec2(0, 0));
  REQUIRE(est.swing_height_m() > 2.0 * spec.multibody.estimator.heading_swing_height_m);
  const double heading0 = est.heading_rad();  // the sole's yaw at the commanded (compensated) joints
  const double bias = 0.02, g = spec.gravity_mps2, imu_dt = 1.0 / spec.multibody.imu.rate_hz;
  double yaw = 0.0, t = 0.0;
  // `seconds` of ticks with the body turning about the vertical at `rate`.
  auto run = [&](double seconds, double rate) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.008)); ++k) {
      for (int i = 0; i < static_cast<int>(std::lround(0.008 / imu_dt)); ++i) {
        yaw += rate * imu_dt;
        const Mat3 R = Eigen::AngleAxisd(yaw, V3::UnitZ()).toRotationMatrix() * R0;
        ImuSample s;
        s.gyro_radps = R.transpose() * V3(0.0, 0.0, rate + bias);
        s.accel_mps2 = R.transpose() * V3(0.0, 0.0, g);
        est.ImuUpdate(s);
      }
      est.Tick(q, Vec2(0, 0), 0.008);
      t += 0.008;
    }
  };
  auto close_window = [&] {  // two exchanges: the same support again, its window closed
    est.Exchange(q);
    est.Exchange(q);
  };
  run(1.0, 0.0);  // still
  close_window();
  REQUIRE(est.heading_ready());
  run(0.2, 0.0);
  run(0.3, 1.0);  // the real turn, 0.3 rad
  run(0.5, 0.0);
  close_window();
  run(0.2, 0.0);
  INFO("drift rate " << est.heading_drift_radps() << " rad/s; heading change " << est.heading_rad() - heading0
                     << " rad; true turn " << yaw << " rad at " << t << " s");
  CHECK(est.heading_drift_radps() == Approx(bias).margin(0.1 * bias));
  CHECK(est.heading_rad() - heading0 == Approx(yaw).margin(0.01));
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
void CheckWalk(const VelocityCommand& v, double duration_s, double settle_s) {
  const Gtx3RobotSpec spec = gtx3_test::Spec();
  const gtx3_test::WalkResult r = gtx3_test::Walk(v, duration_s, settle_s);
  // The controller's own nominal step time for this command, 2τ(ζ(v_y)) (Eq. 2e-2f): the
  // spec's 0.8 s for v_y = 0, longer with a lateral speed (0.93 s lateral, 0.90 s diagonal, as
  // the exact LIPM walks them).
  const double T_nom = control::ComputeNominalGait(DeriveGait(spec), v, Side::kRight).step_time_s;
  INFO("fell " << r.fell << " at " << r.t_fall_s << " s; heading change " << r.yaw_end_rad - r.yaw_start_rad
               << " rad; steps " << r.step_times_s.size() << " mean step " << r.mean_step_time_s << " s (nominal "
               << T_nom << " s); min COP margin " << r.min_cop_margin_m << " m over " << r.cop_samples << " samples");
  REQUIRE_FALSE(r.fell);
  CHECK(r.min_cop_margin_m > -1e-3);
  REQUIRE(r.step_times_s.size() >= 2);
  CHECK(std::abs(r.mean_step_time_s - T_nom) < 0.1 * T_nom);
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
// The world-frame forward speed is the tightest: +24.6 % of the command over 100 episodes
// (gait_diagonal_gtx3.yaml), nearly all of it Eq. (2) itself: with v_y != 0 the half step time
// tau(zeta) grows and s_x grows with sinh(C tau), so on the exact LIPM the same command walks
// 0.061 m/s forward (+21.5 %) and 0.017 m/s sideways (-14.7 %).
TEST_CASE("gtx3 walks diagonally for 20 s", "[gtx3][walk]") {
  VelocityCommand v;
  v.vx_mps = 0.05;
  v.vy_mps = 0.02;
  CheckWalk(v, 20.0, 1.6);
}
// Through 90 degrees in 10 s.
TEST_CASE("gtx3 turns in place through 90 degrees", "[gtx3][walk]") {
  VelocityCommand v;
  v.vyaw_radps = 0.1571;
  CheckWalk(v, 10.0, 1.6);
}
