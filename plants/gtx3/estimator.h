#pragma once
/// Robot-side sensors and state estimation of the GTX-III (docs/plants.md §2.5, §2.7): IMU model
/// and the estimator that turns IMU + joint encoders (no foot sensors) into the Feedback.
///   * IMU: gyro and accelerometer, white noise σ = density·sqrt(rate), a bias drawn per episode,
///     bias random walk, sampled at ImuSpec::rate_hz, in the IMU frame of the URDF.
///   * Attitude: Mahony complementary filter at the IMU rate with accelerometer trust gating.
///   * COM in {A}: the robot's kinematic model at the measured joints, torso roll/pitch from the
///     filter, yaw such that the support foot has yaw 0 (foot flat and fixed), support ankle at
///     the origin of {A}.
///   * Per-axis LIPM Kalman filter (pivot = commanded ZMP) and a forward preview by the latency.
///   * Touchdown: the swing ankle down to the support ankle's height past a swing phase, with a
///     separation lock (the support exchange is detected here, never read from truth).
#include "core/random.h"
#include "core/robot_spec.h"
#include "plants/gtx3/multibody_spec.h"
#include "core/seam.h"
#include "plants/gtx3/kinematics.h"
#include "plants/gtx3/multibody.h"

namespace gaitproof::gtx3 {

struct ImuSample {
  V3 gyro_radps{V3::Zero()};
  V3 accel_mps2{V3::Zero()};
};

/// Additive sensor corruption applied by faults (bias, noise scale per sensor).
struct ImuCorruption {
  V3 gyro_bias{V3::Zero()};
  V3 accel_bias{V3::Zero()};
  double gyro_noise_scale{1.0};
  double accel_noise_scale{1.0};
};

class ImuModel {
 public:
  explicit ImuModel(const ImuSpec& spec) : spec_(spec) {}
  /// Draws the per-episode biases from `rng` and keeps it for the noise.
  void Reset(const RandomStream& rng);
  double period_s() const { return 1.0 / spec_.rate_hz; }
  /// The clean reading (ideal + episode bias + drift + white noise) and the corrupted one.
  void Measure(const ImuIdeal& ideal, const ImuCorruption& fault, ImuSample* clean, ImuSample* faulted);

 private:
  ImuSpec spec_;
  RandomStream rng_;
  V3 gyro_bias_{V3::Zero()}, accel_bias_{V3::Zero()};
  V3 Normal3() { return V3(rng_.Normal(), rng_.Normal(), rng_.Normal()); }
};

class Estimator {
 public:
  Estimator(const Kinematics& kin, const Gtx3RobotSpec& spec);

  /// Starts with the attitude `R_WT` (its roll/pitch only are used), the support side and the
  /// measured joints; the COM state is initialised from the kinematics at velocity com_vel_A.
  void Reset(const Mat3& R_WT, Side support, const JointVector& q_enc, const Vec2& com_vel_A);
  /// The COM acceleration in {A} the joint commands plan until the next call (the pattern
  /// generator's ω²(r − Z)); estimator.accel_compensation_gain of it is taken out of the
  /// accelerometer before the attitude filter reads it as gravity.
  void SetComAcceleration(const Vec2& a_A) { com_acc_A_ = a_A; }
  /// One IMU sample (Mahony update over the IMU period).
  void ImuUpdate(const ImuSample& s);
  /// One control tick with the encoders, the pivot commanded over the tick, `dt_s`.
  void Tick(const JointVector& q_enc, const Vec2& pivot_A, double dt_s);
  /// True when the swing foot is judged down (call after Tick).
  bool TouchdownDetected(double swing_phase) const;
  /// The support exchange: re-expresses the state in the new support frame.
  void Exchange(const JointVector& q_enc);

  /// The Feedback: COM state in {A} forward-predicted by the preview time about `pivot_A`.
  Feedback MakeFeedback(double t_s, std::int64_t step_count, const Vec2& pivot_A) const;

  Side support() const { return support_; }
  const Vec2& com_A() const { return x_; }
  const Vec2& com_vel_A() const { return v_; }
  /// Torso tilt (rad) of the filter's attitude.
  double tilt_rad() const;
  const V3& last_gyro() const { return last_gyro_; }
  double swing_height_m() const { return swing_height_m_; }
  /// Swing ankle in {A} (horizontal) from the encoders and the filter's tilt, last Tick.
  const Vec2& swing_xy_A() const { return swing_xy_; }
  /// Yaw of the support sole in {W} (rad, continuous over exchanges), corrected by the drift
  /// rate of the filter's yaw measured while the support sole is loaded alone.
  double heading_rad() const { return heading_raw_ - (heading_ready() ? heading_drift_radps() : 0.0) * t_s_; }
  /// The filter's yaw drift rate (rad/s) and whether enough quiet support time backs it.
  double heading_drift_radps() const { return quiet_s_ > 0.0 ? quiet_yaw_ / quiet_s_ : 0.0; }
  bool heading_ready() const { return quiet_s_ >= e_.heading_min_window_s; }
  /// Torso pose in {A} from the last kinematic solution.
  const Iso3& torso_A() const { return torso_A_; }

 private:
  void Kinematic(const JointVector& q_enc, V3* com_A, double* swing_height, double* swing_yaw, Vec2* swing_xy);

  const Kinematics& kin_;
  EstimatorSpec e_;
  double omega_{0.0};
  double imu_dt_{0.0};
  double g_{9.81};
  Eigen::Quaterniond att_{Eigen::Quaterniond::Identity()};
  V3 gyro_bias_est_{V3::Zero()};
  V3 last_gyro_{V3::Zero()};
  Side support_{Side::kRight};
  Vec2 x_{0, 0}, v_{0, 0};
  Vec2 com_acc_A_{0, 0};  ///< the planned COM acceleration in {A} (accelerometer compensation)
  Eigen::Matrix2d P_[2];
  double swing_height_m_{0.0};
  Vec2 swing_xy_{0, 0};
  bool lock_released_{false};
  Iso3 torso_A_{Iso3::Identity()};
  double SoleYawW(const JointVector& q_enc) const;
  double heading_raw_{0.0};     ///< support sole yaw in {W}, unwrapped, filter attitude as is
  double t_s_{0.0};             ///< time since Reset
  double t_exchange_s_{0.0};
  double quiet_yaw_{0.0};       ///< yaw change of the support sole over the quiet windows
  double quiet_s_{0.0};         ///< their total duration
  double window_yaw_{0.0};      ///< the open quiet window's yaw change ...
  double window_s_{0.0};        ///< ... and duration (counted when it closes)
  void CloseQuietWindow();
};

}  // namespace gaitproof::gtx3
