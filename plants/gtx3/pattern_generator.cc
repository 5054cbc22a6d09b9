#include "plants/gtx3/pattern_generator.h"

#include <algorithm>
#include <cmath>

namespace gaitproof::gtx3 {

void Quintic::Plan(double p, double v, double a, double target, double tau) {
  const double D = target - p;
  c[0] = p;
  c[1] = v;
  c[2] = 0.5 * a;
  c[3] = (20.0 * D - 12.0 * v * tau - 3.0 * a * tau * tau) / (2.0 * tau * tau * tau);
  c[4] = (-30.0 * D + 16.0 * v * tau + 3.0 * a * tau * tau) / (2.0 * tau * tau * tau * tau);
  c[5] = (12.0 * D - 6.0 * v * tau - a * tau * tau) / (2.0 * tau * tau * tau * tau * tau);
  tau_s = tau;
  t_s = 0.0;
}
void Quintic::Hold(double p) {
  for (double& ci : c) ci = 0.0;
  c[0] = p;
  tau_s = 0.0;
  t_s = 0.0;
}
double Quintic::Pos(double t) const {
  const double s = std::min(t, tau_s);
  return c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
}
double Quintic::Vel(double t) const {
  if (t >= tau_s) return 0.0;
  return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
}
double Quintic::Acc(double t) const {
  if (t >= tau_s) return 0.0;
  return 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
}

PatternGenerator::PatternGenerator(const Kinematics& kin, const Gtx3RobotSpec& spec)
    : kin_(kin), p_(spec.multibody.pattern), servo_(spec.multibody.servo), foot_(spec.foot),
      omega_(DeriveGait(spec).C), mass_kg_(kin.model().TotalMass()), g_(spec.gravity_mps2) {}

void PatternGenerator::Reset(Side support, const Vec2& com_A, const Vec2& com_vel_A, const Vec2& swing_start_A) {
  support_ = support;
  r_ = com_A;
  rd_ = com_vel_A;
  sx_.Hold(swing_start_A.x());
  sy_.Hold(swing_start_A.y());
  syaw_.Hold(0.0);
  target_ = swing_start_A;
  target_yaw_ = 0.0;
  cmd_yaw_ = 0.0;
  heading_error_ = 0.0;
  z_ = 0.0;
  t_swing_s_ = 0.0;
  phase_ = 0.0;
  time_reached_ = false;
  zmp_saturated_ = false;
  ik_saturated_ = false;
  pivot_A_ = Vec2(0, 0);
  torso_guess_A_ = Iso3::Identity();
  torso_guess_A_.translation() = V3(com_A.x(), com_A.y(), p_.com_height_m + 0.03);
  torso_now_A_ = torso_guess_A_;
  PostureNow();
}

JointVector PatternGenerator::Solve(const Vec2& com_A, const Vec2& swing_A, double swing_yaw, double swing_z,
                                    Iso3* torso_A) {
  const double h_a = kin_.ankle_height_m();
  Iso3 X_sup = Iso3::Identity();
  X_sup.translation() = V3(0, 0, h_a);
  Iso3 X_sw = Iso3::Identity();
  X_sw.linear() = RotZ(swing_yaw);
  X_sw.translation() = V3(swing_A.x(), swing_A.y(), h_a + swing_z);
  Iso3 X_T = *torso_A;
  X_T.linear() = RotZ(0.5 * swing_yaw);
  const V3 c_ref(com_A.x(), com_A.y(), p_.com_height_m);
  JointVector q = JointVector::Zero();
  const Side other = Other(support_);
  bool sat = false;
  for (int it = 0; it <= p_.com_iterations; ++it) {
    sat = kin_.LegIk(support_, X_T, X_sup, &q);
    sat |= kin_.LegIk(other, X_T, X_sw, &q);
    if (it == p_.com_iterations) break;
    const V3 e = c_ref - kin_.Com(X_T, q);
    if (e.norm() < p_.com_tolerance_m) break;
    X_T.translation() += p_.com_iteration_gain * e;
  }
  ik_saturated_ = sat;
  *torso_A = X_T;
  return q;
}

JointVector PatternGenerator::PostureNow() {
  return Solve(r_, swing_ref_A(), swing_yaw_ref_rad(), z_, &torso_now_A_);
}

void PatternGenerator::Correct(const Vec2& com_est_A, const Vec2& com_vel_est_A) {
  r_ += p_.com_correction_gain * (com_est_A - r_);
  rd_ += p_.com_velocity_correction_gain * (com_vel_est_A - rd_);
}

JointVector PatternGenerator::Tick(const StepCommand& cmd, double dt_s) {
  // Pivot, clamped to the sole minus the margin.
  const double m = p_.zmp_sole_margin_m;
  Vec2 z = cmd.zmp_A;
  const Vec2 zc(std::clamp(z.x(), foot_.x_back() + m, foot_.x_front() - m),
                std::clamp(z.y(), foot_.y_right() + m, foot_.y_left() - m));
  zmp_saturated_ = (zc - z).norm() > 0.0;
  pivot_A_ = zc;
  // COM reference (the model state; Correct() blends the estimate in after each tick).
  double rx = r_.x(), vx = rd_.x(), ry = r_.y(), vy = rd_.y();
  LipmAdvance(omega_, dt_s, zc.x(), &rx, &vx);
  LipmAdvance(omega_, dt_s, zc.y(), &ry, &vy);
  r_ = Vec2(rx, ry);
  rd_ = Vec2(vx, vy);

  // Swing foot. Commands computed for another support side are ignored (held target).
  t_swing_s_ += dt_s;
  const bool cmd_valid = cmd.support == support_ && std::isfinite(cmd.time_to_touchdown_s);
  const double t_lift = std::max(0.0, t_swing_s_ - p_.ds_time_s);  // time since lift-off
  double t_rem = cmd_valid ? cmd.time_to_touchdown_s - dt_s : 0.0;
  t_rem = std::max(t_rem, p_.min_swing_s - t_swing_s_);
  if (cmd_valid) {
    const Vec2 d = cmd.step_A - target_;
    const double dn = d.norm();
    target_ += dn > p_.max_target_change_m ? Vec2(d * (p_.max_target_change_m / dn)) : d;
    cmd_yaw_ = cmd.step_yaw_rad;
    const double hc = p_.heading_max_correction_rad;
    const double yaw = cmd.step_yaw_rad - std::clamp(p_.heading_gain * heading_error_, -hc, hc);
    target_yaw_ += std::clamp(yaw - target_yaw_, -p_.max_yaw_change_rad, p_.max_yaw_change_rad);
  }
  const bool in_ds = t_swing_s_ <= p_.ds_time_s;
  auto advance = [&](Quintic& qn, double target) {
    const double t1 = qn.t_s + dt_s;
    if (!in_ds && t_rem > p_.freeze_s) {
      qn.Plan(qn.Pos(t1), qn.Vel(t1), qn.Acc(t1), target, t_rem);
    } else {
      qn.t_s = t1;
    }
  };
  if (!in_ds) {
    advance(sx_, target_.x());
    advance(sy_, target_.y());
    advance(syaw_, target_yaw_);
  }
  time_reached_ = t_rem <= 0.0;
  phase_ = in_ds ? 0.0 : std::clamp(t_lift / std::max(t_lift + t_rem, 1e-9), 0.0, 1.0);
  // Lift bump h·64s³(1 − s)³ (peak h at s = ½), and the landing depth blended in with a
  // smoothstep over the last touchdown_ramp_phase of the swing so that the foot does not
  // reach the ground before the planned touchdown.
  auto lift = [&](double s) {
    if (s >= 1.0) return -p_.touchdown_depth_m;
    const double b = s * (1.0 - s);
    const double w = std::clamp((s - (1.0 - p_.touchdown_ramp_phase)) / p_.touchdown_ramp_phase, 0.0, 1.0);
    return p_.lift_height_m * 64.0 * b * b * b - p_.touchdown_depth_m * w * w * (3.0 - 2.0 * w);
  };
  const double z_target = in_ds ? 0.0 : lift(phase_);
  const double dz_max = p_.lift_slew_mps * dt_s;
  z_ += std::clamp(z_target - z_, -dz_max, dz_max);

  torso_now_A_ = torso_guess_A_;
  PostureNow();
  torso_guess_A_ = torso_now_A_;
  // Commands for the reference `preview` seconds ahead (bus latency and the tick's hold).
  const double pv = p_.command_preview_s;
  auto posture_at = [&](double ahead, Iso3* torso, Vec2* com) {
    double px = r_.x(), pvx = rd_.x(), py = r_.y(), pvy = rd_.y();
    LipmAdvance(omega_, ahead, zc.x(), &px, &pvx);
    LipmAdvance(omega_, ahead, zc.y(), &py, &pvy);
    *com = Vec2(px, py);
    const Vec2 sw = in_ds ? swing_ref_A() : Vec2(sx_.Pos(sx_.t_s + ahead), sy_.Pos(sy_.t_s + ahead));
    const double yaw = in_ds ? swing_yaw_ref_rad() : syaw_.Pos(syaw_.t_s + ahead);
    const double s_a = in_ds ? 0.0 : std::clamp((t_lift + ahead) / std::max(t_lift + t_rem, 1e-9), 0.0, 1.0);
    const double dz = dz_max * std::abs(ahead) / dt_s;
    const double z_a = in_ds ? 0.0 : z_ + std::clamp(lift(s_a) - z_, -dz, dz);
    *torso = torso_now_A_;
    return Solve(*com, sw, yaw, z_a, torso);
  };
  Iso3 torso_pv;
  Vec2 com_pv;
  JointVector q = posture_at(pv, &torso_pv, &com_pv);
  if (p_.torque_feedforward_gain > 0.0 || p_.dynamic_feedforward_gain > 0.0) {
    // Inverse servo model (servo compliance compensation): each servo is commanded past the
    // IK angle by the error its P gain needs for the expected torque: the quasi-static joint
    // torque under the LIPM ground reaction at the pivot on the support foot and gravity on
    // the links, plus the servo's own rotor inertia, damping and friction along the planned
    // joint motion (central differences over one tick), plus half the backlash.
    const V3 grf(mass_kg_ * omega_ * omega_ * (com_pv.x() - zc.x()),
                 mass_kg_ * omega_ * omega_ * (com_pv.y() - zc.y()), mass_kg_ * g_);
    JointVector tau =
        p_.torque_feedforward_gain * kin_.StaticTorques(torso_pv, q, support_, V3(zc.x(), zc.y(), 0.0), grf, g_);
    if (p_.dynamic_feedforward_gain > 0.0) {
      const double d = dt_s;
      Iso3 t_m, t_p;
      Vec2 c_m, c_p;
      const JointVector q_m = posture_at(pv - d, &t_m, &c_m);
      const JointVector q_p = posture_at(pv + d, &t_p, &c_p);
      const JointVector qd = (q_p - q_m) / (2.0 * d);
      const JointVector qdd = (q_p - 2.0 * q + q_m) / (d * d);
      for (int i = 0; i < kNumServos; ++i) {
        tau[i] += p_.dynamic_feedforward_gain *
                  (servo_.armature_kgm2 * qdd[i] + servo_.kd_Nms_per_rad * qd[i] +
                   servo_.coulomb_friction_Nm * std::tanh(qd[i] / servo_.coulomb_velocity_radps));
      }
    }
    const double hb = 0.5 * servo_.backlash_rad;
    for (int i = 0; i < kNumServos; ++i) {
      const double e = tau[i] / servo_.kp_Nm_per_rad;
      q[i] += e + (hb > 0.0 ? hb * std::tanh(e / hb) : 0.0);
    }
  }
  return q;
}

void PatternGenerator::Exchange() {
  const Vec2 L = swing_ref_A();
  const double psi = swing_yaw_ref_rad();
  r_ = Rotate(-psi, r_ - L);
  rd_ = Rotate(-psi, rd_);
  const Vec2 old_support = Rotate(-psi, -L);
  sx_.Hold(old_support.x());
  sy_.Hold(old_support.y());
  syaw_.Hold(-psi);
  target_ = old_support;
  target_yaw_ = -psi;
  cmd_yaw_ = -psi;
  support_ = Other(support_);
  z_ = 0.0;
  t_swing_s_ = 0.0;
  phase_ = 0.0;
  time_reached_ = false;
  Iso3 X = Iso3::Identity();
  X.linear() = RotZ(-psi);
  X.translation() = V3(-L.x(), -L.y(), 0.0);
  X.translation() = X.linear() * X.translation();
  torso_guess_A_ = X * torso_guess_A_;
  torso_now_A_ = torso_guess_A_;
}

}  // namespace gaitproof::gtx3
