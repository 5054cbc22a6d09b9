#include "plants/gtx3/estimator.h"

#include <algorithm>
#include <cmath>

#include "plants/gtx3/pattern_generator.h"

namespace gaitproof::gtx3 {

void ImuModel::Reset(const RandomStream& rng) {
  rng_ = rng;
  gyro_bias_ = spec_.gyro_bias_sigma_radps * Normal3();
  accel_bias_ = spec_.accel_bias_sigma_mps2 * Normal3();
}

void ImuModel::Measure(const ImuIdeal& ideal, const ImuCorruption& fault, ImuSample* clean, ImuSample* faulted) {
  const double dt = period_s();
  gyro_bias_ += spec_.gyro_bias_walk_radps_per_sqrts * std::sqrt(dt) * Normal3();
  accel_bias_ += spec_.accel_bias_walk_mps2_per_sqrts * std::sqrt(dt) * Normal3();
  const double sg = spec_.gyro_noise_density_radps_per_sqrtHz * std::sqrt(spec_.rate_hz);
  const double sa = spec_.accel_noise_density_mps2_per_sqrtHz * std::sqrt(spec_.rate_hz);
  const V3 ng = Normal3(), na = Normal3();
  clean->gyro_radps = ideal.gyro_radps + gyro_bias_ + sg * ng;
  clean->accel_mps2 = ideal.specific_force_mps2 + accel_bias_ + sa * na;
  faulted->gyro_radps = ideal.gyro_radps + gyro_bias_ + fault.gyro_bias + fault.gyro_noise_scale * sg * ng;
  faulted->accel_mps2 = ideal.specific_force_mps2 + accel_bias_ + fault.accel_bias + fault.accel_noise_scale * sa * na;
}

Estimator::Estimator(const Kinematics& kin, const Gtx3RobotSpec& spec)
    : kin_(kin), e_(spec.multibody.estimator), omega_(DeriveGait(spec).C),
      imu_dt_(1.0 / spec.multibody.imu.rate_hz), g_(spec.gravity_mps2) {}

void Estimator::Reset(const Mat3& R_WT, Side support, const JointVector& q_enc, const Vec2& com_vel_A) {
  att_ = Eigen::Quaterniond(R_WT).normalized();
  gyro_bias_est_.setZero();
  last_gyro_.setZero();
  support_ = support;
  V3 c;
  double sh = 0, syaw = 0;
  Vec2 sxy;
  Kinematic(q_enc, &c, &sh, &syaw, &sxy);
  x_ = c.head<2>();
  com_acc_A_.setZero();
  v_ = com_vel_A;
  for (auto& P : P_) P = Eigen::Vector2d(e_.kf_position_sigma_m * e_.kf_position_sigma_m, 0.01).asDiagonal();
  swing_height_m_ = sh;
  lock_released_ = false;
  heading_raw_ = SoleYawW(q_enc);
  t_s_ = 0.0;
  t_exchange_s_ = 0.0;
  quiet_yaw_ = 0.0;
  quiet_s_ = 0.0;
  window_yaw_ = 0.0;
  window_s_ = 0.0;
}

double Estimator::SoleYawW(const JointVector& q_enc) const {
  Iso3 X = Iso3::Identity();
  X.linear() = att_.toRotationMatrix();
  const Mat3 R = kin_.FootPose(support_, X, q_enc).linear();
  return std::atan2(R(1, 0), R(0, 0));
}

void Estimator::ImuUpdate(const ImuSample& s) {
  // The torso accelerates with the COM: the planned acceleration in {A} is taken out of the
  // specific force, in the body frame of the last kinematic solution.
  const V3 a = s.accel_mps2 - e_.accel_compensation_gain *
                                  (torso_A_.linear().transpose() * V3(com_acc_A_.x(), com_acc_A_.y(), 0.0));
  const double an = a.norm();
  V3 w = s.gyro_radps - gyro_bias_est_;
  last_gyro_ = w;
  if (an > 0.0) {
    const V3 up_meas = a / an;
    const V3 up_pred = att_.conjugate() * V3::UnitZ();
    const V3 err = up_meas.cross(up_pred);
    const double trust = std::clamp(1.0 - std::abs(an - g_) / (e_.accel_trust_tolerance * g_), 0.0, 1.0);
    gyro_bias_est_ -= e_.mahony_ki_radps2 * trust * err * imu_dt_;
    w += e_.mahony_kp_radps * trust * err;
  }
  const V3 th = w * imu_dt_;
  const double ang = th.norm();
  if (ang > 0.0) att_ = (att_ * Eigen::Quaterniond(Eigen::AngleAxisd(ang, th / ang))).normalized();
}

double Estimator::tilt_rad() const {
  const Mat3 R = att_.toRotationMatrix();
  return std::atan2(std::hypot(R(0, 2), R(1, 2)), R(2, 2));
}

void Estimator::Kinematic(const JointVector& q_enc, V3* com_A, double* swing_height, double* swing_yaw,
                          Vec2* swing_xy) {
  // Tilt only (yaw removed): R0 has the filter's gravity direction.
  const Mat3 R = att_.toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Mat3 R0 = RotZ(-yaw) * R;
  Iso3 X = Iso3::Identity();
  X.linear() = R0;
  const Iso3 F = kin_.FootPose(support_, X, q_enc);
  const double psi = std::atan2(F.linear()(1, 0), F.linear()(0, 0));
  X.linear() = RotZ(-psi) * R0;
  const Iso3 F2 = kin_.FootPose(support_, X, q_enc);
  X.translation() = V3(0, 0, kin_.ankle_height_m()) - F2.translation();
  torso_A_ = X;
  *com_A = kin_.Com(X, q_enc);
  const Iso3 S = kin_.FootPose(Other(support_), X, q_enc);
  *swing_height = S.translation().z() - kin_.ankle_height_m();
  *swing_yaw = std::atan2(S.linear()(1, 0), S.linear()(0, 0));
  *swing_xy = S.translation().head<2>();
}

void Estimator::Tick(const JointVector& q_enc, const Vec2& pivot_A, double dt_s) {
  const double h = dt_s;
  const double ch = std::cosh(omega_ * h), sh = std::sinh(omega_ * h);
  Eigen::Matrix2d Phi;
  Phi << ch, sh / omega_, omega_ * sh, ch;
  const double qa = e_.kf_accel_sigma_mps2 * e_.kf_accel_sigma_mps2;
  Eigen::Matrix2d Q;
  Q << h * h * h / 3.0, h * h / 2.0, h * h / 2.0, h;
  Q *= qa;
  V3 c;
  double syaw = 0;
  Kinematic(q_enc, &c, &swing_height_m_, &syaw, &swing_xy_);
  if (swing_height_m_ > e_.lock_separation_m) lock_released_ = true;
  // Heading: the support sole's yaw in {W}, unwrapped tick to tick. While the swing foot is up
  // and the exchange has settled, the loaded sole does not turn: its apparent turn is the
  // filter's yaw drift (gyro bias about the vertical), averaged over all such windows.
  t_s_ += dt_s;
  const double d_yaw = std::remainder(SoleYawW(q_enc) - heading_raw_, 2.0 * M_PI);
  heading_raw_ += d_yaw;
  if (swing_height_m_ > e_.heading_swing_height_m && t_s_ - t_exchange_s_ > e_.heading_settle_s) {
    window_yaw_ += d_yaw;
    window_s_ += dt_s;
  } else {
    CloseQuietWindow();
  }
  const double r = e_.kf_position_sigma_m * e_.kf_position_sigma_m;
  for (int ax = 0; ax < 2; ++ax) {
    double xs = x_[ax], vs = v_[ax];
    LipmAdvance(omega_, h, pivot_A[ax], &xs, &vs);
    Eigen::Matrix2d& P = P_[ax];
    P = Phi * P * Phi.transpose() + Q;
    const double innov = c[ax] - xs;
    const double S = P(0, 0) + r;
    const Eigen::Vector2d K = P.col(0) / S;
    xs += K[0] * innov;
    vs += K[1] * innov;
    P = (Eigen::Matrix2d::Identity() - K * Eigen::RowVector2d(1.0, 0.0)) * P;
    x_[ax] = xs;
    v_[ax] = vs;
  }
}

void Estimator::CloseQuietWindow() {
  // A window whose sole turned faster than any plausible gyro bias saw the sole really turn
  // (a slip on a corner): it says nothing about the drift and is left out.
  if (window_s_ > 0.0 && std::abs(window_yaw_) <= e_.heading_max_drift_radps * window_s_) {
    quiet_yaw_ += window_yaw_;
    quiet_s_ += window_s_;
  }
  window_yaw_ = 0.0;
  window_s_ = 0.0;
}

bool Estimator::TouchdownDetected(double swing_phase) const {
  return lock_released_ && swing_phase >= e_.min_swing_phase && swing_height_m_ < e_.touchdown_height_m;
}

void Estimator::Exchange(const JointVector& q_enc) {
  CloseQuietWindow();
  V3 c_old;
  double sh = 0, syaw = 0;
  Vec2 sxy;
  Kinematic(q_enc, &c_old, &sh, &syaw, &sxy);
  support_ = Other(support_);
  V3 c;
  Kinematic(q_enc, &c, &sh, &syaw, &sxy);
  // The old support seen from the new one has yaw −ψ: v_new = R(−ψ)·v_old.
  v_ = Rotate(syaw, v_);
  x_ = c.head<2>();
  com_acc_A_ = Rotate(syaw, com_acc_A_);
  for (auto& P : P_) {
    P(0, 0) = e_.kf_position_sigma_m * e_.kf_position_sigma_m;
    P(0, 1) = P(1, 0) = 0.0;
  }
  swing_height_m_ = sh;
  lock_released_ = false;
  // The new support sole's yaw: the heading jumps by the feet's relative yaw, not by drift.
  heading_raw_ += std::remainder(SoleYawW(q_enc) - heading_raw_, 2.0 * M_PI);
  t_exchange_s_ = t_s_;
}

Feedback Estimator::MakeFeedback(double t_s, std::int64_t step_count, const Vec2& pivot_A) const {
  Feedback fb;
  fb.t_s = t_s;
  fb.support = support_;
  fb.step_count = step_count;
  double x = x_.x(), vx = v_.x(), y = x_.y(), vy = v_.y();
  LipmAdvance(omega_, e_.preview_s, pivot_A.x(), &x, &vx);
  LipmAdvance(omega_, e_.preview_s, pivot_A.y(), &y, &vy);
  fb.com_A = Vec2(x, y);
  fb.com_vel_A = Vec2(vx, vy);
  return fb;
}

}  // namespace gaitproof::gtx3
