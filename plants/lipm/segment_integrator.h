#pragma once
/// A SUNDIALS integrator of the LIPM over segments of constant inputs (lipm_dynamics.h), as the
/// plant drives it: restart at a segment whose inputs differ, integrate on to the segment end.
/// The integrated state is y = (c_x − p_x, c_y − p_y, ċ_x, ċ_y), axes of {W}, relative to the
/// segment's pivot p: relative tolerances then scale with the lean (centimetres), not with the
/// distance walked from the origin of {W}. Implementations own their SUNDIALS objects (RAII),
/// are created once per plant and reused across episodes; Restart and Integrate allocate
/// nothing.
#include <sundials/sundials_nvector.h>

#include <memory>

#include "core/plant.h"
#include "core/types.h"
#include "plants/lipm/lipm_dynamics.h"
#include "plants/lipm/lipm_plant.h"

namespace gaitproof::lipm {

/// Writes the integrated state of a SUNDIALS segment: position relative to the segment's pivot
/// (so the tolerance scales with the lean, not with the distance walked), then velocity, in {W}.
inline void PackSegmentState(const Vec2& c_W, const Vec2& v_W, const SegmentInputs& inputs,
                             N_Vector y_vec) {
  realtype* y = N_VGetArrayPointer(y_vec);
  y[0] = c_W.x() - inputs.pivot_W.x();
  y[1] = c_W.y() - inputs.pivot_W.y();
  y[2] = v_W.x();
  y[3] = v_W.y();
}

class SegmentIntegrator {
 public:
  virtual ~SegmentIntegrator() = default;

  /// Reinitialises at local time 0 from (c, v) in {W} with new constant `inputs`. The solver's
  /// own counters are folded into Counters() first. `continues`: this segment follows the
  /// previous one in the same episode (so step-size history may be reused); false at Reset,
  /// so that an episode never depends on the one before.
  virtual void Restart(const Vec2& c_W, const Vec2& v_W, const SegmentInputs& inputs,
                       bool continues) = 0;

  /// Integrates on by h_s > 0 with the stop time at the segment end (the last step lands on
  /// it). On success writes the state to (c, v) and returns true; on a solver error flag
  /// leaves (c, v) untouched and returns false.
  virtual bool Integrate(double h_s, Vec2* c_W, Vec2* v_W) = 0;

  /// Work since the last ZeroCounters(): steps, RHS evaluations, reinitialisations.
  virtual PlantCounters Counters() const = 0;
  virtual void ZeroCounters() = 0;
};

/// CVODE (options.cvode_method, nonlinear_solver, rtol, atol, max_order, reuse_step_size,
/// nonlinear_convergence_coef, max_steps_per_segment). Throws RuntimeFailure if SUNDIALS refuses.
std::unique_ptr<SegmentIntegrator> MakeCvodeIntegrator(const LipmOptions& options);

/// ARKODE ERKStep, explicit Dormand–Prince 5(4) with adaptive steps (rtol, atol,
/// max_steps_per_segment), its first step after each restart set to the segment length: a
/// one-step method restarts at full order, so a short segment usually takes one step.
std::unique_ptr<SegmentIntegrator> MakeErkIntegrator(const LipmOptions& options);

/// ẏ = f(y) for the state above (CVRhsFn / ARKRhsFn); `user_data` is a SegmentInputs.
int SegmentRhs(double t, N_Vector y, N_Vector ydot, void* user_data);

/// SUNDIALS error handler that drops the text: failures become a typed SolverStatus recorded
/// in the episode (plant.h), not lines flooding a campaign's log.
void SilentErrorHandler(int code, const char* module, const char* function, char* msg,
                        void* data);

}  // namespace gaitproof::lipm
