#pragma once
/// The exact linear inverted pendulum plant ("lipm", docs/plants.md §1): the ideal robot.
///
/// Model (docs/plants.md §1.1; docs/controller.md §3; docs/monitors.md §1.3, §3.1). A point
/// mass m at constant height z0 above flat ground, in {W}:
///
///   c̈_W = ω²(c_W − p_W) + F_xy/m,   ω² = max(g_eff, 0)/z0,   g_eff = g − F_z/m,
///
/// where F is the sum of the active pushes (AddPush; F_z > 0 is an upward push, which lowers the
/// effective gravity) and p_W the pivot. With g_eff ≤ 0 the pendulum has no support: the pivot
/// force vanishes (c̈ = F_xy/m, the height stays z0), and Truth reports zmp_valid = false.
/// g is RobotSpec::gravity_mps2; ω uses the geometric g/z0, never the controller's tuned C.
///
/// The pivot. For a command computed in the support frame {A} (ankle a_W, yaw θ):
///   p_W = a_W + R(θ)·sat(zmp_A),
/// where sat() clamps each coordinate to the stance sole rectangle of RobotSpec::foot,
/// x ∈ [x_back, x_front], y ∈ [y_right, y_left] about the ankle; clamping sets
/// Truth::zmp_saturated. The pivot therefore never leaves the sole.
///
/// The support exchange. The command's time_to_touchdown_s dT places the exchange at exactly
/// t + dT when dT ≤ dt_s (dT ≤ 0: at once, at the start of the interval). The new support ankle
/// is at step_A = (L_x, L_y) in the old {A} with yaw step_yaw_rad ψ relative to it; the old support
/// foot becomes the swing foot and keeps its last stance pose (not in contact); λ flips,
/// step_count increments, t_since_exchange restarts. The COM is continuous in {W}, so in the new
/// {A} it reads R(−ψ)(c − L), velocity R(−ψ)ċ (docs/controller.md §5.6, TV-10). For the rest of
/// that control period the pivot is the new ankle (zmp offset 0): the command in hand was
/// computed for the old foot, and the controller's next command takes over at the next tick.
///
/// Integration. The interval handed to Advance is cut into segments of constant input at the
/// exchange and at every push edge (start and end of each push, pushes may overlap). Each
/// segment is integrated by SUNDIALS ARKODE's explicit Runge-Kutta (the default) or CVODE (stop
/// time at the segment end, a reinit at the segment start whenever its inputs differ in any bit
/// from the previous segment's), or by the closed form lipm::Propagate plus the constant-force
/// term (the reference).
///
/// Failure. Numerical trouble never throws out of Advance: a non-finite command or state gives
/// Truth::solver = kNonFinite, a solver error flag kFailure; the physics then stops (state,
/// support and counters freeze) while the clock keeps following the control ticks. Misuse
/// (dt_s ≤ 0 or non-finite, a command for the other support side, a non-finite push) throws
/// InputError at the boundary.
///
/// Divergence guard (docs/plants.md §1.4, docs/monitors.md §3.1). Once |c_W − a_W| exceeds
/// divergence_guard_m at the end of a segment, the state freezes (solver stays kOk): the point mass
/// only diverges after a fall. Keep the guard above z0·tan(45°) so the fall monitor's 45° lean
/// limit is crossed before the freeze (the default 0.5 m gives 63° for z0 = 0.256 m).
///
/// Truth after Advance describes the end of the interval: zmp_W is the pivot in effect then
/// (the new ankle if the exchange fell on the end), g_eff and zmp_valid those of the last
/// segment, zmp_saturated whether any segment of the interval applied a saturated pivot.
///
/// Threading and memory: one instance runs one episode at a time on one thread. One CVODE (or
/// ARKODE) instance per plant, created by MakeLipmPlant and reused across episodes through
/// Reset; Advance allocates nothing.
#include <cstdint>
#include <memory>
#include <string>

#include "core/config.h"
#include "core/plant.h"
#include "core/robot_spec.h"

namespace gaitproof {

/// Options of the LIPM plant. The CVODE defaults were chosen by measurement (figures in
/// tests/bench/bench_lipm.cc): the cheapest variant that keeps the per-segment error against
/// the closed form well below 1e-9 m for 8 ms segments at walking leans.
struct LipmOptions {
  /// "arkode_erk" (the default): SUNDIALS ARKODE explicit Dormand–Prince 5(4), which restarts
  /// at full order and so usually takes one step per 8 ms segment (about 4x cheaper than CVODE
  /// at the same tolerances; chosen by measurement, docs/measurements.md). "cvode": SUNDIALS CVODE
  /// (the design's first integrator; it restarts at order 1 at every segment and takes about 11
  /// steps). "closed_form": the exact per-segment solution (the test oracle, and the cheapest).
  std::string integrator{"arkode_erk"};
  /// CVODE linear multistep family: "adams" (non-stiff; the LIPM is not stiff) or "bdf".
  std::string cvode_method{"adams"};
  /// CVODE nonlinear solver: "fixed_point" (functional iteration, no Jacobian) or "newton"
  /// (dense direct linear solver with the analytic Jacobian).
  std::string nonlinear_solver{"fixed_point"};
  /// Relative tolerance (CVODE and ARKODE). The per-segment error is about rtol × the lean |c − p|:
  /// 1e-9 keeps 8 ms segments within 1e-10 m at 0.1 m lean (1e-8 already misses 1e-9 m
  /// there); each factor 10 costs about 10 % more steps.
  double rtol{1e-9};
  /// Absolute tolerance on every state component [m, m/s] (CVODE and ARKODE).
  double atol{1e-11};
  /// Safety factor of the corrector's convergence test (CVodeSetNonlinConvCoef; CVODE's own
  /// default is 0.1). The local error test still bounds the error; 0.5 saves about a third of
  /// the RHS evaluations (about one corrector iteration per step) at equal accuracy.
  double nonlinear_convergence_coef{0.5};
  /// Maximum method order (Adams ≤ 12, BDF ≤ 5). Every reinit restarts at order 1.
  int max_order{12};
  /// Start each reinitialised segment with the initial step CVODE chose for the previous one
  /// (CVodeSetInitStep) instead of a new estimate (which costs RHS evaluations). The first
  /// segment of an episode always estimates, so episodes stay independent.
  bool reuse_step_size{true};
  /// Solver work limit per segment (CVodeSetMaxNumSteps, ERKStepSetMaxNumSteps); hitting it is
  /// a kFailure.
  int max_steps_per_segment{500};
  /// Freeze the state once the COM is further than this from the stance ankle [m].
  double divergence_guard_m{0.5};
  /// Events (exchange, push edges) closer than this to the start or the end of a segment are
  /// moved onto it, so that no segment is shorter than this [s].
  double event_time_tolerance_s{1e-9};

  template <class A>
  void Visit(A& a) {
    a.Choice("integrator", integrator, {"cvode", "arkode_erk", "closed_form"});
    a.Choice("cvode_method", cvode_method, {"adams", "bdf"});
    a.Choice("nonlinear_solver", nonlinear_solver, {"fixed_point", "newton"});
    a.Field("rtol", rtol, Range::Open(0.0, 1.0));
    a.Field("atol", atol, Range::Positive());
    a.Field("nonlinear_convergence_coef", nonlinear_convergence_coef, Range::Positive());
    a.Field("max_order", max_order, Range::Closed(1.0, 12.0));
    a.Field("reuse_step_size", reuse_step_size);
    a.Field("max_steps_per_segment", max_steps_per_segment, Range::Closed(1.0, 1.0e9));
    a.Field("divergence_guard_m", divergence_guard_m, Range::Positive());
    a.Field("event_time_tolerance_s", event_time_tolerance_s, Range::Open(0.0, 1e-3));
  }

  /// Cross-field and range checks (also for options built in code). Throws InputError naming
  /// `origin` and the key.
  void Validate(const std::string& origin) const;
};

/// Creates the LIPM plant for `spec` (mass_kg, com_height_m, gravity_mps2, foot, gait.beta_m).
/// Throws InputError for invalid options; RuntimeFailure if SUNDIALS cannot be set up.
std::unique_ptr<Plant> MakeLipmPlant(const RobotSpec& spec, const LipmOptions& options);

}  // namespace gaitproof
