#pragma once
/// The servo's torque law (docs/plants.md §2.3; ServoSpec in plants/gtx3/multibody_spec.h):
/// PD on the backlash dead band, Coulomb friction, torque-speed saturation. One law for every
/// engine (plants/gtx3/physics.h): the Simbody force element and the semi-implicit stepper
/// (multibody.cc) and the MuJoCo motors (plants/gtx3_mujoco) evaluate this function.
#include <algorithm>
#include <cmath>

#include "plants/gtx3/multibody_spec.h"

namespace gaitproof::gtx3 {

/// Torque of a servo with target `target` and torque-limit scale `scale` at joint angle q and
/// rate u, with its own stiffness k = −∂τ/∂q and damping d = −∂τ/∂u (both ≥ 0; what the
/// semi-implicit integrator treats implicitly) when the pointers are not null.
inline double ServoTorque(const ServoSpec& spec, double target, double scale, double q, double u, double* k,
                          double* d) {
  const double half_backlash = 0.5 * spec.backlash_rad;
  const double e_raw = target - q;
  double e = e_raw;
  double de_dq = -1.0;
  if (half_backlash > 0.0) {
    const double th = std::tanh(e_raw / half_backlash);
    e -= half_backlash * th;
    de_dq = -(th * th);  // −(1 − sech²)
  }
  const double tc = std::tanh(u / spec.coulomb_velocity_radps);
  double tau = spec.kp_Nm_per_rad * e - spec.kd_Nms_per_rad * u - spec.coulomb_friction_Nm * tc;
  double kk = -spec.kp_Nm_per_rad * de_dq;
  double dd = spec.kd_Nms_per_rad + spec.coulomb_friction_Nm / spec.coulomb_velocity_radps * (1.0 - tc * tc);
  const double sign = tau >= 0.0 ? 1.0 : -1.0;
  const double line = 1.0 - sign * u / spec.no_load_speed_radps;
  const double tau_max = scale * spec.stall_torque_Nm * std::clamp(line, 0.0, 1.0);
  if (std::abs(tau) > tau_max) {
    tau = sign * tau_max;
    kk = 0.0;
    dd = (line > 0.0 && line < 1.0) ? scale * spec.stall_torque_Nm / spec.no_load_speed_radps : 0.0;
  }
  if (k != nullptr) *k = kk;
  if (d != nullptr) *d = dd;
  return tau;
}

}  // namespace gaitproof::gtx3
