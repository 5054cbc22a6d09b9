#pragma once
/// SUNDIALS CVODE (6.4) integrating the LIPM over segments of constant inputs
/// (lipm_dynamics.h). Its state is y = (c_x − p_x, c_y − p_y, ċ_x, ċ_y), axes of {W}, relative
/// to the segment's pivot p: the relative tolerance then scales with the lean, a few
/// centimetres, not with the distance walked from the origin of {W}. RAII owner of the SUNContext, the vector,
/// the CVODE memory and the (optional) Newton linear solver; created once per plant and reused
/// across episodes. Restart and Integrate allocate nothing.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

#include "core/plant.h"
#include "core/types.h"
#include "plants/lipm/lipm_dynamics.h"
#include "plants/lipm/lipm_plant.h"

namespace gaitproof::lipm {

class CvodeLipm {
 public:
  /// Sets CVODE up from `options` (method, nonlinear solver, tolerances, order, work limit).
  /// Throws RuntimeFailure if SUNDIALS refuses.
  explicit CvodeLipm(const LipmOptions& options);
  ~CvodeLipm();
  CvodeLipm(const CvodeLipm&) = delete;
  CvodeLipm& operator=(const CvodeLipm&) = delete;

  /// CVodeReInit at local time 0 from state (c, v) in {W} with new constant `inputs`. CVODE's own
  /// step and RHS counters are folded into Counters() before the reinit resets them. With
  /// `continues` (a segment following the previous one in the same episode) and
  /// LipmOptions::reuse_step_size, the first step is the one CVODE chose for the previous
  /// segment (segments restart alike, at order 1);
  /// otherwise CVODE estimates it, so that an episode never depends on the one before.
  void Restart(const Vec2& c_W, const Vec2& v_W, const SegmentInputs& inputs, bool continues);

  /// Integrates the current segment on by h_s > 0 (stop time at its end, so the step lands on
  /// it exactly). On success writes the state into (c, v) and returns true; on a CVODE error
  /// flag leaves (c, v) untouched and returns false.
  bool Integrate(double h_s, Vec2* c_W, Vec2* v_W);

  /// Work since the last ZeroCounters(): steps, RHS evaluations, reinits.
  PlantCounters Counters() const;
  void ZeroCounters();

 private:
  void Check(int flag, const char* what) const;

  bool reuse_step_size_{false};
  SUNContext context_{nullptr};
  N_Vector y_{nullptr};
  SUNMatrix matrix_{nullptr};                  // Newton only
  SUNLinearSolver linear_solver_{nullptr};     // Newton only
  SUNNonlinearSolver nonlinear_solver_{nullptr};  // fixed point only
  void* cvode_{nullptr};
  SegmentInputs inputs_;         // read by the RHS through user data
  double t_local_s_{0.0};        // CVODE's time, from the last reinit
  PlantCounters folded_;         // counters of CVODE runs before the last reinit
};

}  // namespace gaitproof::lipm
