#pragma once
/// The nominal gait of the paper, Eq. (2a)–(2f) (docs/controller.md §4): the CoM state at which
/// the next support exchange should happen, in the current support-ankle frame {A}.
///
/// Conventions (core/types.h, docs/controller.md §2): λ = Lambda(support) = +1 when the right foot
/// supports, y to the left; in nominal walking λ·c_y > 0. Every function here is pure and
/// reads its numbers from GaitParameters (core/robot_spec.h, DeriveGait).
#include "core/lipm.h"
#include "core/robot_spec.h"
#include "core/seam.h"
#include "core/types.h"

namespace gaitproof::control {

/// Horizontal CoM state in {A}, per axis: x = (c_x, ċ_x), y = (c_y, ċ_y).
struct AxisPair {
  lipm::AxisState x;
  lipm::AxisState y;
};

/// The command restricted to the domain of Eq. (2): |v_x| ≤ v_x^max, |v_y| ≤ v_y^max,
/// |v_θ| ≤ v_θ^max (docs/controller.md §12 #2). Each component is clamped on its own.
VelocityCommand LimitVelocity(const GaitParameters& g, const VelocityCommand& v);

/// Eq. (2e) with |v_y|: ζ = β + (|v_y|/v_y^max)(δ − β) [m]. Precondition: |v_y| ≤ v_y^max.
double LeadingExchangeDistance(const GaitParameters& g, double vy_mps);

/// Eq. (2f): the apex-to-exchange time of a lateral pendulum whose exchange lies at distance
/// r from the ankle, τ(r) = acosh(r/α)/C [s]. Precondition: r ≥ α.
double HalfStepTime(const GaitParameters& g, double r_m);

/// Eq. (2a) side rule: true when the step supported by `support` is the leading (long) step,
/// λ = sgn(v_y) with v_y ≠ 0.
bool IsLeadingStep(const VelocityCommand& v, Side support);

/// Result of Eq. (2a)–(2f) for one support phase.
struct NominalGait {
  double zeta_m{0.0};       ///< ζ, Eq. (2e)
  double tau_s{0.0};        ///< τ(ζ), Eq. (2f), the same for both legs (docs/controller.md §12 #4)
  double step_time_s{0.0};  ///< T_nom = 2τ, the value T̆ is reset to at each exchange
  AxisPair exchange;        ///< s = (s_x, ṡ_x, s_y, ṡ_y) in {A}, Eq. (2a)–(2d)
};

/// Eq. (2a)–(2f) for command `v` (limited by LimitVelocity first) and support `support`:
///   s_y = λζ on the leading step, λβ otherwise;  ṡ_y = λ C sqrt(s_y² − α²);
///   s_x = (φ v_x/(C v_x^max)) sinh(Cτ);           ṡ_x = (φ v_x/v_x^max) cosh(Cτ).
NominalGait ComputeNominalGait(const GaitParameters& g, const VelocityCommand& v, Side support);

/// The nominal start-of-step CoM state in {A} for support `support` (docs/controller.md §4,
/// "Nominal start-of-step state"; §11 TV-2): the mirror image of the previous step's
/// exchange state,
///   (−s_x, ṡ_x, λ r, −λ C sqrt(r² − α²)),
/// where r = |s_y| of the previous support phase (the other leg).
AxisPair NominalStartState(const GaitParameters& g, const VelocityCommand& v, Side support);

/// The feed-forward yaw ψ [rad] of the next foot relative to the support foot (docs/controller.md
/// §7): ψ = γ v_θ/v_θ^max on the opening step (λ = sgn(v_θ)), 0 on the closing step.
double NominalStepYaw(const GaitParameters& g, const VelocityCommand& v, Side support);

/// Foot placement of docs/controller.md §5.3/§5.5 for a predicted end-of-step state c' (in {A}):
///   F_y = λ sqrt(ċ'_y²/C² + α²),  F_x = (ċ'_x/C) tanh(Cτ);  L = c' + F.
/// Returns L (support ankle → new ankle, in {A}), unclamped.
Vec2 FootPlacement(const GaitParameters& g, Side support, double tau_s, const AxisPair& end_state);

}  // namespace gaitproof::control
