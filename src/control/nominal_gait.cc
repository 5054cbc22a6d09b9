#include "control/nominal_gait.h"

#include <algorithm>
#include <cmath>

namespace gaitproof::control {
namespace {

double ClampAbs(double v, double max_abs) { return std::clamp(v, -max_abs, max_abs); }

double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// Eq. (2b): the exchange velocity that has the same lateral orbital energy as the apex at α.
double ExchangeSpeed(const GaitParameters& g, double r_m) {
  return g.C * std::sqrt(std::max(r_m * r_m - g.alpha * g.alpha, 0.0));
}

// Lateral exchange distance |s_y| of the support phase on `support`.
double ExchangeDistance(const GaitParameters& g, const VelocityCommand& v, Side support) {
  return IsLeadingStep(v, support) ? LeadingExchangeDistance(g, v.vy_mps) : g.beta;
}

}  // namespace

VelocityCommand LimitVelocity(const GaitParameters& g, const VelocityCommand& v) {
  VelocityCommand out;
  out.vx_mps = ClampAbs(v.vx_mps, g.vx_max);
  out.vy_mps = ClampAbs(v.vy_mps, g.vy_max);
  out.vyaw_radps = ClampAbs(v.vyaw_radps, g.vyaw_max);
  return out;
}

double LeadingExchangeDistance(const GaitParameters& g, double vy_mps) {
  return g.beta + (std::abs(vy_mps) / g.vy_max) * (g.delta - g.beta);
}

double HalfStepTime(const GaitParameters& g, double r_m) { return lipm::TimeFromApex(r_m, g.alpha, g.C); }

bool IsLeadingStep(const VelocityCommand& v, Side support) {
  return v.vy_mps != 0.0 && Lambda(support) == Sign(v.vy_mps);
}

NominalGait ComputeNominalGait(const GaitParameters& g, const VelocityCommand& v_in, Side support) {
  const VelocityCommand v = LimitVelocity(g, v_in);
  const double lambda = Lambda(support);
  NominalGait n;
  n.zeta_m = LeadingExchangeDistance(g, v.vy_mps);
  n.tau_s = HalfStepTime(g, n.zeta_m);
  n.step_time_s = 2.0 * n.tau_s;
  const double r = ExchangeDistance(g, v, support);
  n.exchange.y = {lambda * r, lambda * ExchangeSpeed(g, r)};
  const double v_apex = g.phi * v.vx_mps / g.vx_max;  // sagittal apex velocity
  n.exchange.x = {(v_apex / g.C) * std::sinh(g.C * n.tau_s), v_apex * std::cosh(g.C * n.tau_s)};
  return n;
}

AxisPair NominalStartState(const GaitParameters& g, const VelocityCommand& v_in, Side support) {
  const VelocityCommand v = LimitVelocity(g, v_in);
  const double lambda = Lambda(support);
  // Both legs share τ(ζ), so the sagittal exchange state of the previous phase is this one's.
  const NominalGait n = ComputeNominalGait(g, v, support);
  const double r_prev = ExchangeDistance(g, v, Other(support));
  AxisPair s;
  s.x = {-n.exchange.x.x, n.exchange.x.v};
  s.y = {lambda * r_prev, -lambda * ExchangeSpeed(g, r_prev)};
  return s;
}

double NominalStepYaw(const GaitParameters& g, const VelocityCommand& v_in, Side support) {
  const VelocityCommand v = LimitVelocity(g, v_in);
  if (v.vyaw_radps == 0.0 || Lambda(support) != Sign(v.vyaw_radps)) return 0.0;
  return g.gamma * v.vyaw_radps / g.vyaw_max;
}

Vec2 FootPlacement(const GaitParameters& g, Side support, double tau_s, const AxisPair& end_state) {
  const double foot_y = Lambda(support) * lipm::PivotDistanceToApex(end_state.y.v, g.alpha, g.C);
  const double foot_x = (end_state.x.v / g.C) * std::tanh(g.C * tau_s);
  return Vec2(end_state.x.x + foot_x, end_state.y.x + foot_y);
}

}  // namespace gaitproof::control
