#pragma once
/// Parameters of the multibody (Simbody) plant: the `multibody:` section of the robot spec,
/// which core keeps untyped (RobotSpec::plant_sections) and this plant loads and validates.
/// Depends on core only (built even when Simbody is not, so that every build resolves the
/// section identically). The defaults and where they come from: docs/plants.md §2.1-2.8 (model,
/// servos, contact, IMU, pattern generator, IK, estimator, integrator) and plants/gtx3/README.md.
/// SI units; angles in radians.
#include <string>
#include <vector>

#include "core/config.h"
#include "core/robot_spec.h"

namespace gaitproof {

/// Names of the model's links and joints (the URDF is the single source of the geometry).
struct MultibodyNames {
  std::string torso_link{"torso"};
  std::string imu_link{"imu_link"};
  std::string right_foot_link{"r_foot"};
  std::string left_foot_link{"l_foot"};
  /// Leg joints in chain order: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll.
  std::vector<std::string> right_leg_joints{"r_hip_yaw", "r_hip_roll", "r_hip_pitch",
                                            "r_knee", "r_ankle_pitch", "r_ankle_roll"};
  std::vector<std::string> left_leg_joints{"l_hip_yaw", "l_hip_roll", "l_hip_pitch",
                                           "l_knee", "l_ankle_pitch", "l_ankle_roll"};

  template <class A>
  void Visit(A& a) {
    a.Field("torso_link", torso_link);
    a.Field("imu_link", imu_link);
    a.Field("right_foot_link", right_foot_link);
    a.Field("left_foot_link", left_foot_link);
    a.Field("right_leg_joints", right_leg_joints);
    a.Field("left_leg_joints", left_leg_joints);
  }
};

/// Position servo (MX-64 class; docs/plants.md §2.3, plants/gtx3/README.md "Servos and armature").
/// Same for every joint.
///   τ = sat( Kp·deadzone(q_cmd(t − latency) − q, backlash/2) − Kd·q̇ − τ_c·tanh(q̇/v_c), ±τ_max(q̇) )
///   τ_max(q̇) = τ_stall·clamp(1 − sign(τ)·q̇/ω_noload, 0, 1)
struct ServoSpec {
  double kp_Nm_per_rad{30.9};          ///< 21.1 (XM430, menagerie OP3) × 6.0/4.1 for MX-64
  double kd_Nms_per_rad{1.1};          ///< joint damping of the servo loop
  double stall_torque_Nm{6.0};         ///< MX-64 at 12 V
  double no_load_speed_radps{6.6};     ///< MX-64 at 12 V
  double coulomb_friction_Nm{0.03};    ///< smoothed by tanh(q̇ / coulomb_velocity_radps)
  double coulomb_velocity_radps{0.01};
  double backlash_rad{0.00576};        ///< 0.33° peak-to-peak dead band (smoothed)
  double encoder_counts_per_rev{4096}; ///< 12-bit absolute encoder (0.088°)
  double latency_s{0.0085};            ///< bus latency: one 8 ms cycle + 0.5 ms status return
  double armature_kgm2{0.045};         ///< reflected rotor inertia J_a about the joint axis
  double gear_ratio{200.0};            ///< N: the rotor turns N times the joint
  double rotor_mass_kg{0.005};         ///< geared_rotor: rotor mass, taken out of its carrier link
  /// "geared_rotor": a rotor body per joint on the parent, coupled q_r = N·q (reference);
  /// "joint_space": J_a added to the joint's diagonal entry of the mass matrix, the N → ∞
  ///   limit of the geared rotor (as MuJoCo's and Drake's armature; integrator semi_implicit);
  /// "link_inertia": J_a added to the child body (cheap, distorts the body dynamics);
  /// "none": no reflected inertia (stiff).
  std::string armature_model{"none"};

  template <class A>
  void Visit(A& a) {
    a.Field("kp_Nm_per_rad", kp_Nm_per_rad, Range::Positive());
    a.Field("kd_Nms_per_rad", kd_Nms_per_rad, Range::NonNegative());
    a.Field("stall_torque_Nm", stall_torque_Nm, Range::Positive());
    a.Field("no_load_speed_radps", no_load_speed_radps, Range::Positive());
    a.Field("coulomb_friction_Nm", coulomb_friction_Nm, Range::NonNegative());
    a.Field("coulomb_velocity_radps", coulomb_velocity_radps, Range::Positive());
    a.Field("backlash_rad", backlash_rad, Range::NonNegative());
    a.Field("encoder_counts_per_rev", encoder_counts_per_rev, Range::AtLeast(2.0));
    a.Field("latency_s", latency_s, Range::Closed(0.0, 0.1));
    a.Field("armature_kgm2", armature_kgm2, Range::NonNegative());
    a.Field("gear_ratio", gear_ratio, Range::AtLeast(1.0));
    a.Field("rotor_mass_kg", rotor_mass_kg, Range::Positive());
    a.Choice("armature_model", armature_model, {"geared_rotor", "joint_space", "link_inertia", "none"});
  }
};

/// 6-axis MEMS IMU (docs/plants.md §2.5). Discrete noise σ = density·sqrt(rate).
struct ImuSpec {
  double rate_hz{500.0};
  double gyro_noise_density_radps_per_sqrtHz{8.7e-5};
  double accel_noise_density_mps2_per_sqrtHz{3.9e-3};
  double gyro_bias_sigma_radps{0.00873};        ///< per-episode constant bias, N(0, (0.5°/s)²)
  double accel_bias_sigma_mps2{0.02};           ///< per-episode constant bias
  double gyro_bias_walk_radps_per_sqrts{2.0e-6};  ///< bias random walk (≈ 4°/h instability)
  double accel_bias_walk_mps2_per_sqrts{1.0e-4};  ///< bias random walk [assumption]

  template <class A>
  void Visit(A& a) {
    a.Field("rate_hz", rate_hz, Range::Positive());
    a.Field("gyro_noise_density_radps_per_sqrtHz", gyro_noise_density_radps_per_sqrtHz, Range::NonNegative());
    a.Field("accel_noise_density_mps2_per_sqrtHz", accel_noise_density_mps2_per_sqrtHz, Range::NonNegative());
    a.Field("gyro_bias_sigma_radps", gyro_bias_sigma_radps, Range::NonNegative());
    a.Field("accel_bias_sigma_mps2", accel_bias_sigma_mps2, Range::NonNegative());
    a.Field("gyro_bias_walk_radps_per_sqrts", gyro_bias_walk_radps_per_sqrts, Range::NonNegative());
    a.Field("accel_bias_walk_mps2_per_sqrts", accel_bias_walk_mps2_per_sqrts, Range::NonNegative());
  }
};

/// Compliant sphere/half-space contact (Hertz + Hunt-Crossley, regularised Coulomb friction;
/// docs/plants.md §2.4). Every URDF <collision><sphere> is a contact sphere.
struct ContactSpec {
  double stiffness_Pa{1.0e7};            ///< effective modulus E: F = (4/3)E·sqrt(R)·x^1.5
  double dissipation_s_per_m{1.5};       ///< Hunt-Crossley c: F·(1 + 1.5·c·ẋ)
  double static_friction{0.9};
  double dynamic_friction{0.8};
  double viscous_friction_s_per_m{0.0};
  double transition_velocity_mps{0.01};  ///< slip speed at which static friction peaks
  double non_foot_threshold_N{1.0};      ///< non-foot contact above this ⇒ Truth.non_foot_contact
  /// Foot in contact above foot_on_N, out below foot_off_N (hysteresis). Kept small: a foot
  /// carrying F while not "in contact" moves the COP off the reported polygon by up to
  /// F/(m·g) × the foot spacing (3 N ⇒ ≈ 6 mm at 0.1 m).
  double foot_on_N{0.5};
  double foot_off_N{0.2};
  double zmp_valid_on_weight_fraction{0.10};   ///< docs/monitors.md §1.3: valid above 0.10·m·g
  double zmp_valid_off_weight_fraction{0.05};  ///< invalid below 0.05·m·g

  template <class A>
  void Visit(A& a) {
    a.Field("stiffness_Pa", stiffness_Pa, Range::Positive());
    a.Field("dissipation_s_per_m", dissipation_s_per_m, Range::NonNegative());
    a.Field("static_friction", static_friction, Range::NonNegative());
    a.Field("dynamic_friction", dynamic_friction, Range::NonNegative());
    a.Field("viscous_friction_s_per_m", viscous_friction_s_per_m, Range::NonNegative());
    a.Field("transition_velocity_mps", transition_velocity_mps, Range::Positive());
    a.Field("non_foot_threshold_N", non_foot_threshold_N, Range::NonNegative());
    a.Field("foot_on_N", foot_on_N, Range::NonNegative());
    a.Field("foot_off_N", foot_off_N, Range::NonNegative());
    a.Field("zmp_valid_on_weight_fraction", zmp_valid_on_weight_fraction, Range::Closed(0.0, 1.0));
    a.Field("zmp_valid_off_weight_fraction", zmp_valid_off_weight_fraction, Range::Closed(0.0, 1.0));
  }
};

/// Simbody integrator for the sampled 8 ms loop (docs/plants.md §2.8; choice measured, see
/// plants/gtx3/README.md).
struct IntegratorSpec {
  /// "semi_implicit": fixed-step semi-implicit Euler over Simbody's dynamics, linearly
  /// implicit in each servo's own stiffness and damping, with the joint_space armature
  /// (plants/gtx3/multibody.h); Simbody's error-controlled integrators: "rkm"
  /// Runge-Kutta-Merson, "rk3", "cpodes" (BDF), "see2".
  std::string method{"cpodes"};
  double accuracy{1.0e-3};     ///< error-controlled integrators only
  double step_s{0.001};        ///< semi_implicit only: the fixed step
  /// semi_implicit only: a step that would change any generalized velocity by more than this
  /// (rad/s or m/s) is taken as four quarter steps instead, down to step_s/64; beyond that the
  /// step is a solver failure. Far above what the servos and contacts can do in a step, so
  /// normal steps are never split.
  double max_velocity_change{10.0};
  double max_step_s{0.0};      ///< 0: no limit
  double constraint_tolerance{0.0};  ///< rotor coupler tolerance; 0: Simbody's default

  template <class A>
  void Visit(A& a) {
    a.Choice("method", method, {"semi_implicit", "rkm", "rk3", "cpodes", "see2"});
    a.Field("accuracy", accuracy, Range::Open(0.0, 1.0));
    a.Field("step_s", step_s, Range::OpenClosed(0.0, 0.008));
    a.Field("max_velocity_change", max_velocity_change, Range::Positive());
    a.Field("max_step_s", max_step_s, Range::NonNegative());
    a.Field("constraint_tolerance", constraint_tolerance, Range::Closed(0.0, 1.0));
  }
};

/// Pattern generator and whole-body-COM IK (docs/plants.md §2.6).
struct PatternGeneratorSpec {
  double com_height_m{0.245};        ///< walking-posture COM height (knees bent)
  double lift_height_m{0.025};       ///< swing-foot apex above the ground
  double touchdown_depth_m{0.002};   ///< the swing reference ends this far below the ground ...
  double touchdown_ramp_phase{0.02}; ///< ... reached over this last fraction of the swing phase
  double ds_time_s{0.016};           ///< after an exchange the new swing foot stays down
  double min_swing_s{0.25};          ///< never touch down sooner than this after lift-off
  double freeze_s{0.04};             ///< stop re-planning the swing this close to touchdown
  double max_target_change_m{0.01};  ///< per tick, on the foothold target
  double max_yaw_change_rad{0.02};   ///< per tick, on the foothold yaw
  double lift_slew_mps{0.5};         ///< bound on the lift reference rate
  /// k_c, k_v: per tick, the model state (COM reference) is pulled towards the estimate by
  /// these fractions of the position and velocity differences (docs/plants.md §2.7).
  double com_correction_gain{0.01};
  double com_velocity_correction_gain{0.01};
  double zmp_sole_margin_m{0.005};   ///< the pivot is clamped to the sole minus this
  double command_preview_s{0.0125};  ///< commands are for the reference this far ahead: bus latency + half a tick
  double knee_min_rad{0.1};          ///< IK soft stop off the straight-knee singularity
  /// Servo compliance compensation: commands offset by gain·τ_expected/Kp (+ half backlash),
  /// τ_expected from the model's statics under the LIPM ground reaction; 0 turns it off.
  double torque_feedforward_gain{1.0};
  /// ... and by gain·(J_a·q̈ + Kd·q̇ + friction)/Kp along the planned joint motion.
  double dynamic_feedforward_gain{1.0};
  /// Heading hold: each foothold's yaw is the commanded one less heading_gain × the estimated
  /// heading error (support sole yaw against the sum of the commanded step yaws), the
  /// correction bounded by heading_max_correction_rad; 0 turns it off.
  double heading_gain{0.0};
  double heading_max_correction_rad{0.05};
  int com_iterations{4};             ///< whole-body COM fixed-point iterations per tick
  double com_iteration_gain{1.25};
  double com_tolerance_m{1.0e-4};
  double standing_knee_rad{0.6};     ///< knee flexion of the standing start posture (guess for IK)

  template <class A>
  void Visit(A& a) {
    a.Field("com_height_m", com_height_m, Range::Positive());
    a.Field("lift_height_m", lift_height_m, Range::NonNegative());
    a.Field("touchdown_depth_m", touchdown_depth_m, Range::NonNegative());
    a.Field("touchdown_ramp_phase", touchdown_ramp_phase, Range::OpenClosed(0.0, 1.0));
    a.Field("ds_time_s", ds_time_s, Range::Closed(0.0, 0.2));
    a.Field("min_swing_s", min_swing_s, Range::NonNegative());
    a.Field("freeze_s", freeze_s, Range::NonNegative());
    a.Field("max_target_change_m", max_target_change_m, Range::Positive());
    a.Field("max_yaw_change_rad", max_yaw_change_rad, Range::Positive());
    a.Field("lift_slew_mps", lift_slew_mps, Range::Positive());
    a.Field("com_correction_gain", com_correction_gain, Range::Closed(0.0, 1.0));
    a.Field("com_velocity_correction_gain", com_velocity_correction_gain, Range::Closed(0.0, 1.0));
    a.Field("zmp_sole_margin_m", zmp_sole_margin_m, Range::NonNegative());
    a.Field("command_preview_s", command_preview_s, Range::Closed(0.0, 0.2));
    a.Field("knee_min_rad", knee_min_rad, Range::Closed(0.0, 1.0));
    a.Field("torque_feedforward_gain", torque_feedforward_gain, Range::Closed(0.0, 1.5));
    a.Field("dynamic_feedforward_gain", dynamic_feedforward_gain, Range::Closed(0.0, 1.5));
    a.Field("heading_gain", heading_gain, Range::Closed(0.0, 1.0));
    a.Field("heading_max_correction_rad", heading_max_correction_rad, Range::Closed(0.0, 0.3));
    a.Field("com_iterations", com_iterations, Range::Closed(0, 20));
    a.Field("com_iteration_gain", com_iteration_gain, Range::Open(0.0, 2.0));
    a.Field("com_tolerance_m", com_tolerance_m, Range::Positive());
    a.Field("standing_knee_rad", standing_knee_rad, Range::Closed(0.0, 2.0));
  }
};

/// State estimator from IMU + encoders only (docs/plants.md §2.7).
struct EstimatorSpec {
  double mahony_kp_radps{1.0};
  double mahony_ki_radps2{0.03};
  double accel_trust_tolerance{0.15};  ///< K_tol: accel trusted while ||a| − g| < K_tol·g
  /// The accelerometer less this fraction of the planned COM acceleration (the pattern
  /// generator's ω²(r − Z)) before the attitude filter takes it as gravity's direction; 0 off.
  double accel_compensation_gain{0.0};
  double kf_accel_sigma_mps2{0.5};     ///< process noise (white acceleration)
  double kf_position_sigma_m{0.0025};  ///< kinematic COM measurement noise
  double touchdown_height_m{0.002};    ///< swing ankle this close to the support ankle height ⇒ down
  double min_swing_phase{0.98};        ///< exchange accepted only past this swing phase (earlier: the controller's dT rules)
  double lock_separation_m{0.005};     ///< re-arm the detector after the feet separate this much
  double preview_s{0.02};              ///< feedback forward-predicted by this latency (estimate only)
  /// What the Feedback reports: "estimate" (the Kalman filter, forward-predicted by
  /// preview_s) or "model_blend" (the pattern generator's model state after the adaptation
  /// blend towards the estimate, the state the joint commands realise; docs/plants.md §2.7).
  std::string feedback{"model_blend"};
  /// Heading: the support sole's yaw in {W} from the attitude filter and the encoders, less
  /// the filter's yaw drift rate, measured while the support sole cannot turn (the swing ankle
  /// above heading_swing_height_m and heading_settle_s past the exchange: the sole is loaded
  /// alone there), once heading_min_window_s of such time is gathered.
  double heading_swing_height_m{0.005};
  double heading_settle_s{0.1};
  double heading_min_window_s{0.5};
  /// A quiet window whose sole turned faster than this is a real turn (a slip), not drift.
  double heading_max_drift_radps{0.05};
  double fall_tilt_rad{0.52};          ///< robot-side fall detector: tilt above this ...
  double fall_rate_radps{1.0};         ///< ... and |gyro| above this ...
  int fall_ticks{3};                   ///< ... for this many ticks ⇒ servos hold

  template <class A>
  void Visit(A& a) {
    a.Field("mahony_kp_radps", mahony_kp_radps, Range::NonNegative());
    a.Field("mahony_ki_radps2", mahony_ki_radps2, Range::NonNegative());
    a.Field("accel_trust_tolerance", accel_trust_tolerance, Range::Positive());
    a.Field("accel_compensation_gain", accel_compensation_gain, Range::Closed(0.0, 1.0));
    a.Field("kf_accel_sigma_mps2", kf_accel_sigma_mps2, Range::Positive());
    a.Field("kf_position_sigma_m", kf_position_sigma_m, Range::Positive());
    a.Field("touchdown_height_m", touchdown_height_m, Range::NonNegative());
    a.Field("min_swing_phase", min_swing_phase, Range::Closed(0.0, 1.0));
    a.Field("lock_separation_m", lock_separation_m, Range::NonNegative());
    a.Field("preview_s", preview_s, Range::Closed(0.0, 0.2));
    a.Choice("feedback", feedback, {"estimate", "model_blend"});
    a.Field("heading_swing_height_m", heading_swing_height_m, Range::NonNegative());
    a.Field("heading_settle_s", heading_settle_s, Range::NonNegative());
    a.Field("heading_min_window_s", heading_min_window_s, Range::Positive());
    a.Field("heading_max_drift_radps", heading_max_drift_radps, Range::Positive());
    a.Field("fall_tilt_rad", fall_tilt_rad, Range::Positive());
    a.Field("fall_rate_radps", fall_rate_radps, Range::NonNegative());
    a.Field("fall_ticks", fall_ticks, Range::Closed(1, 1000));
  }
};

struct MultibodySpec {
  std::string urdf{"plants/gtx3/gtx3.urdf"};  ///< absolute, or relative to the repository root
  double control_period_s{0.008};             ///< the robot's servo/bus cycle (docs/plants.md §2.1)
  MultibodyNames names;
  ServoSpec servo;
  ImuSpec imu;
  ContactSpec contact;
  IntegratorSpec integrator;
  PatternGeneratorSpec pattern;
  EstimatorSpec estimator;

  template <class A>
  void Visit(A& a) {
    a.Field("urdf", urdf);
    a.Field("control_period_s", control_period_s, Range::OpenClosed(0.0, 0.1));
    a.Field("names", names);
    a.Field("servo", servo);
    a.Field("imu", imu);
    a.Field("contact", contact);
    a.Field("integrator", integrator);
    a.Field("pattern", pattern);
    a.Field("estimator", estimator);
  }
};

/// Cross-field checks of the section (its integrator against its armature model). Throws
/// InputError "<origin>: key 'multibody.<key>': ...".
void ValidateMultibody(const MultibodySpec& spec, const std::string& origin);

/// The section's key in the robot spec.
inline constexpr const char* kMultibodySection = "multibody";

/// Loads and validates the section `node` (an absent node gives the defaults). Field errors
/// name the node's file and key; cross-field errors name `origin`.
MultibodySpec LoadMultibodySpec(const ConfigNode& node, const std::string& origin);

/// The robot spec as the GTX-III plant reads it: the shared spec plus its own section.
struct Gtx3RobotSpec : RobotSpec {
  MultibodySpec multibody;
};

/// The shared spec with its `multibody:` section loaded and validated.
Gtx3RobotSpec ToGtx3RobotSpec(const RobotSpec& spec);

/// Loads and validates a robot spec file, its `multibody:` section included.
Gtx3RobotSpec LoadGtx3RobotSpec(const std::string& file);

}  // namespace gaitproof
