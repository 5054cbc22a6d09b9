#pragma once
/// SUNDIALS CVODE (6.4) as the LIPM's SegmentIntegrator (segment_integrator.h). RAII owner of
/// the SUNContext, the vector, the CVODE memory and the Newton linear solver or the fixed-point
/// nonlinear solver.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

#include "plants/lipm/segment_integrator.h"

namespace gaitproof::lipm {

class CvodeLipm final : public SegmentIntegrator {
 public:
  /// Sets CVODE up from `options` (method, nonlinear solver, tolerances, order, work limit).
  /// Throws RuntimeFailure if SUNDIALS refuses.
  explicit CvodeLipm(const LipmOptions& options);
  ~CvodeLipm() override;
  CvodeLipm(const CvodeLipm&) = delete;
  CvodeLipm& operator=(const CvodeLipm&) = delete;

  /// CVodeReInit (which zeroes CVODE's counters: they are folded first). With `continues` and
  /// LipmOptions::reuse_step_size the first step is the one CVODE chose for the previous
  /// segment (segments restart alike, at order 1); otherwise CVODE estimates it.
  void Restart(const Vec2& c_W, const Vec2& v_W, const SegmentInputs& inputs,
               bool continues) override;
  bool Integrate(double h_s, Vec2* c_W, Vec2* v_W) override;
  PlantCounters Counters() const override;
  void ZeroCounters() override;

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
