// Exploratory trace driver (not a test): runs the unchanged controller in closed loop with the
// gtx3 plant and writes one CSV row per control tick with Truth, Feedback, StepCommand and the
// robot-side internals (plants/gtx3/tools/README.md).
//
//   gtx3_trace SPEC.yaml OUT.csv DURATION_S VX VY VYAW [PUSH_T PUSH_DUR FX FY] [KIND]
//
// GTX3_TRACE_SEED and GTX3_TRACE_EPISODE (default 1 and 0) pick the plant's noise: those of a
// campaign's episode (its seed and index) replay that episode's IMU noise and biases.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "control/controller.h"
#include "core/robot_spec.h"
#include "plants/gtx3/gtx3_plant.h"

namespace {
constexpr int kMinArgs = 7;
constexpr int kPushArgs = 11;
}  // namespace

int main(int argc, char** argv) {
  using namespace gaitproof;
  if (argc < kMinArgs) {
    std::cerr << "usage: gtx3_trace SPEC.yaml OUT.csv DURATION_S VX VY VYAW [PUSH_T PUSH_DUR FX FY] [KIND]\n";
    return 2;
  }
  const Gtx3RobotSpec spec = LoadGtx3RobotSpec(argv[1]);
  std::ofstream out(argv[2]);
  const double duration = std::atof(argv[3]);
  VelocityCommand v;
  v.vx_mps = std::atof(argv[4]);
  v.vy_mps = std::atof(argv[5]);
  v.vyaw_radps = std::atof(argv[6]);
  auto plant = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  if (argc >= kPushArgs) {
    Push p;
    p.t_start_s = std::atof(argv[7]);
    p.duration_s = std::atof(argv[8]);
    p.force_W = Vec3(std::atof(argv[9]), std::atof(argv[10]), 0.0);
    plant->AddPush(p);
  }
  ControllerOptions opt;
  // KIND "hold": no controller; balance on the right leg with the pivot under the ankle and
  // the swing foot held up (a fixed command that never reaches touchdown).
  const bool hold = argc > kPushArgs && std::string(argv[kPushArgs]) == "hold";
  if (argc > kPushArgs && !hold) opt.kind = argv[kPushArgs];
  auto ctrl = MakeController(opt, spec);
  InitialState init = ctrl->NominalStart(v);
  if (hold) init = InitialState{};
  // GTX3_TRACE_SEED / GTX3_TRACE_EPISODE: the noise of a campaign's episode (seed, index).
  const char* seed_env = std::getenv("GTX3_TRACE_SEED");
  const char* episode_env = std::getenv("GTX3_TRACE_EPISODE");
  const std::uint64_t seed = seed_env != nullptr ? std::strtoull(seed_env, nullptr, 10) : 1;
  const std::uint64_t episode = episode_env != nullptr ? std::strtoull(episode_env, nullptr, 10) : 0;
  plant->Reset(init, RandomStream(seed, episode, "plant"));
  Feedback fb = plant->GetFeedback();
  ctrl->Reset(fb, v);
  out << "t,sup_fb,steps_fb,fb_cx,fb_cy,fb_vx,fb_vy,cmd_sup,cmd_zx,cmd_zy,cmd_dT,cmd_Lx,cmd_Ly,cmd_yaw,"
         "tr_cx_A,tr_cy_A,tr_vx_A,tr_vy_A,com_z,tilt,zmp_x_A,zmp_y_A,zmp_valid,r_contact,l_contact,tr_sup,"
         "ref_cx,ref_cy,ref_vx,ref_vy,piv_x,piv_y,sw_x,sw_y,phase,ik_sat,est_cx,est_cy,est_vx,est_vy,"
         "est_tilt,sw_h,hold,tr_sw_x_A,tr_sw_y_A,com_Wx,com_Wy,torso_roll,torso_pitch,rfoot_roll,rfoot_pitch,lfoot_roll,lfoot_pitch,rfoot_yaw,lfoot_yaw,r_hipyaw_cmd,l_hipyaw_cmd,r_hipyaw_q,l_hipyaw_q,heading_est,heading_cmd,heading_drift,rsole_x_W,rsole_y_W,lsole_x_W,lsole_y_W,est_sw_x,est_sw_y\n";
  const int n = static_cast<int>(std::lround(duration / opt.period_s));
  Gtx3Internals in;
  for (int k = 0; k < n; ++k) {
    StepCommand cmd;
    if (hold) {
      cmd.step_A = Vec2(0.0, 2.0 * spec.gait.beta_m);
    } else {
      cmd = ctrl->Update(fb, v);
    }
    plant->Advance(cmd, opt.period_s);
    fb = plant->GetFeedback();
    const Truth& tr = plant->GetTruth();
    ReadGtx3Internals(*plant, &in);
    const Pose2& sp = tr.feet[static_cast<std::size_t>(FootIndex(fb.support))].pose;
    const Pose2& sw = tr.feet[static_cast<std::size_t>(FootIndex(Other(fb.support)))].pose;
    const Vec2 c = sp.ToLocal(tr.com_W.head<2>());
    const Vec2 cv = sp.DirToLocal(tr.com_vel_W.head<2>());
    const Vec2 z = sp.ToLocal(tr.zmp_W);
    const Vec2 s = sp.ToLocal(sw.p_W);
    out << tr.t_s << ',' << Lambda(fb.support) << ',' << fb.step_count << ',' << fb.com_A.x() << ','
        << fb.com_A.y() << ',' << fb.com_vel_A.x() << ',' << fb.com_vel_A.y() << ',' << Lambda(cmd.support) << ','
        << cmd.zmp_A.x() << ',' << cmd.zmp_A.y() << ',' << cmd.time_to_touchdown_s << ',' << cmd.step_A.x() << ','
        << cmd.step_A.y() << ',' << cmd.step_yaw_rad << ',' << c.x() << ',' << c.y() << ',' << cv.x() << ','
        << cv.y() << ',' << tr.com_height_m << ',' << tr.tilt_rad << ',' << z.x() << ',' << z.y() << ','
        << tr.zmp_valid << ',' << tr.feet[0].in_contact << ',' << tr.feet[1].in_contact << ','
        << Lambda(tr.support) << ',' << in.com_ref_A.x() << ',' << in.com_ref_A.y() << ','
        << in.com_ref_vel_A.x() << ',' << in.com_ref_vel_A.y() << ',' << in.pivot_A.x() << ',' << in.pivot_A.y()
        << ',' << in.swing_ref_A.x() << ',' << in.swing_ref_A.y() << ',' << in.swing_phase << ','
        << in.ik_saturated << ',' << in.est_com_A.x() << ',' << in.est_com_A.y() << ',' << in.est_com_vel_A.x()
        << ',' << in.est_com_vel_A.y() << ',' << in.est_tilt_rad << ',' << in.est_swing_height_m << ','
        << in.fall_hold << ',' << s.x() << ',' << s.y() << ',' << tr.com_W.x() << ',' << tr.com_W.y() << ',' << in.torso_roll_pitch.x()
        << ',' << in.torso_roll_pitch.y() << ',' << in.foot_roll_pitch[0].x() << ',' << in.foot_roll_pitch[0].y()
        << ',' << in.foot_roll_pitch[1].x() << ',' << in.foot_roll_pitch[1].y() << ',' << in.foot_yaw_W[0] << ','
        << in.foot_yaw_W[1] << ',' << in.servo_command[0] << ',' << in.servo_command[6] << ',' << in.joint_q[0] << ','
        << in.joint_q[6] << ',' << in.heading_est_rad << ',' << in.heading_commanded_rad << ','
        << in.heading_drift_radps << ',' << in.sole_centre_W[0].x() << ',' << in.sole_centre_W[0].y() << ','
        << in.sole_centre_W[1].x() << ',' << in.sole_centre_W[1].y() << ',' << in.est_swing_A.x() << ','
        << in.est_swing_A.y() << '\n';
    if (tr.solver != SolverStatus::kOk || tr.tilt_rad > 1.2) break;
  }
  return 0;
}
