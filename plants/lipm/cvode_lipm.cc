#include "plants/lipm/cvode_lipm.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <string>

#include "core/error.h"

namespace gaitproof::lipm {
namespace {

constexpr sunindextype kStateSize = 4;  // (c_x − p_x, c_y − p_y, ċ_x, ċ_y)

// ∂f/∂y, constant within a segment.
int Jacobian(realtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, SUNMatrix J, void* user_data,
             N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  const auto& in = *static_cast<const SegmentInputs*>(user_data);
  SUNMatZero(J);
  SM_ELEMENT_D(J, 0, 2) = 1.0;
  SM_ELEMENT_D(J, 1, 3) = 1.0;
  SM_ELEMENT_D(J, 2, 0) = in.omega_sq;
  SM_ELEMENT_D(J, 3, 1) = in.omega_sq;
  return 0;
}

}  // namespace

int SegmentRhs(double /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto& in = *static_cast<const SegmentInputs*>(user_data);
  const realtype* s = N_VGetArrayPointer(y);
  realtype* d = N_VGetArrayPointer(ydot);
  d[0] = s[2];
  d[1] = s[3];
  d[2] = in.omega_sq * s[0] + in.accel_W.x();
  d[3] = in.omega_sq * s[1] + in.accel_W.y();
  return 0;
}

void SilentErrorHandler(int /*code*/, const char* /*module*/, const char* /*function*/,
                        char* /*msg*/, void* /*data*/) {}

std::unique_ptr<SegmentIntegrator> MakeCvodeIntegrator(const LipmOptions& options) {
  return std::make_unique<CvodeLipm>(options);
}

CvodeLipm::CvodeLipm(const LipmOptions& options) : reuse_step_size_(options.reuse_step_size) {
  if (SUNContext_Create(nullptr, &context_) != 0 || context_ == nullptr)
    throw RuntimeFailure("SUNContext_Create failed");
  y_ = N_VNew_Serial(kStateSize, context_);
  if (y_ == nullptr) throw RuntimeFailure("N_VNew_Serial failed");
  N_VConst(0.0, y_);
  const int method = options.cvode_method == "bdf" ? CV_BDF : CV_ADAMS;
  cvode_ = CVodeCreate(method, context_);
  if (cvode_ == nullptr) throw RuntimeFailure("CVodeCreate failed");
  Check(CVodeInit(cvode_, SegmentRhs, 0.0, y_), "CVodeInit");
  Check(CVodeSetErrHandlerFn(cvode_, SilentErrorHandler, nullptr), "CVodeSetErrHandlerFn");
  Check(CVodeSStolerances(cvode_, options.rtol, options.atol), "CVodeSStolerances");
  Check(CVodeSetUserData(cvode_, &inputs_), "CVodeSetUserData");
  Check(CVodeSetMaxOrd(cvode_, options.max_order), "CVodeSetMaxOrd");
  Check(CVodeSetMaxNumSteps(cvode_, options.max_steps_per_segment), "CVodeSetMaxNumSteps");
  Check(CVodeSetNonlinConvCoef(cvode_, options.nonlinear_convergence_coef),
        "CVodeSetNonlinConvCoef");
  if (options.nonlinear_solver == "newton") {
    matrix_ = SUNDenseMatrix(kStateSize, kStateSize, context_);
    if (matrix_ == nullptr) throw RuntimeFailure("SUNDenseMatrix failed");
    linear_solver_ = SUNLinSol_Dense(y_, matrix_, context_);
    if (linear_solver_ == nullptr) throw RuntimeFailure("SUNLinSol_Dense failed");
    Check(CVodeSetLinearSolver(cvode_, linear_solver_, matrix_), "CVodeSetLinearSolver");
    Check(CVodeSetJacFn(cvode_, Jacobian), "CVodeSetJacFn");
  } else {
    nonlinear_solver_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
    if (nonlinear_solver_ == nullptr) throw RuntimeFailure("SUNNonlinSol_FixedPoint failed");
    Check(CVodeSetNonlinearSolver(cvode_, nonlinear_solver_), "CVodeSetNonlinearSolver");
  }
}

CvodeLipm::~CvodeLipm() {
  if (cvode_ != nullptr) CVodeFree(&cvode_);
  if (nonlinear_solver_ != nullptr) SUNNonlinSolFree(nonlinear_solver_);
  if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
  if (matrix_ != nullptr) SUNMatDestroy(matrix_);
  if (y_ != nullptr) N_VDestroy(y_);
  if (context_ != nullptr) SUNContext_Free(&context_);
}

void CvodeLipm::Check(int flag, const char* what) const {
  if (flag < 0) throw RuntimeFailure(std::string("CVODE set-up: ") + what + " returned " +
                                     std::to_string(flag));
}

void CvodeLipm::Restart(const Vec2& c_W, const Vec2& v_W, const SegmentInputs& inputs,
                        bool continues) {
  long int steps = 0, rhs = 0, rhs_ls = 0;
  CVodeGetNumSteps(cvode_, &steps);
  CVodeGetNumRhsEvals(cvode_, &rhs);
  if (linear_solver_ != nullptr) CVodeGetNumLinRhsEvals(cvode_, &rhs_ls);
  folded_.integrator_steps += steps;
  folded_.rhs_evaluations += rhs + rhs_ls;
  folded_.reinitialisations += 1;
  realtype h_last = 0.0;
  if (reuse_step_size_ && continues) CVodeGetActualInitStep(cvode_, &h_last);

  inputs_ = inputs;
  PackSegmentState(c_W, v_W, inputs, y_);
  t_local_s_ = 0.0;
  CVodeReInit(cvode_, 0.0, y_);
  // 0 asks CVODE for its own estimate.
  if (reuse_step_size_) CVodeSetInitStep(cvode_, h_last > 0.0 ? h_last : 0.0);
}

bool CvodeLipm::Integrate(double h_s, Vec2* c_W, Vec2* v_W) {
  const realtype t_stop = t_local_s_ + h_s;
  if (CVodeSetStopTime(cvode_, t_stop) < 0) return false;
  realtype t_reached = t_local_s_;
  const int flag = CVode(cvode_, t_stop, y_, &t_reached, CV_NORMAL);
  if (flag < 0) return false;
  t_local_s_ = t_stop;
  const realtype* y = N_VGetArrayPointer(y_);
  *c_W = Vec2(y[0], y[1]) + inputs_.pivot_W;
  *v_W = Vec2(y[2], y[3]);
  return true;
}

PlantCounters CvodeLipm::Counters() const {
  long int steps = 0, rhs = 0, rhs_ls = 0;
  CVodeGetNumSteps(cvode_, &steps);
  CVodeGetNumRhsEvals(cvode_, &rhs);
  if (linear_solver_ != nullptr) CVodeGetNumLinRhsEvals(cvode_, &rhs_ls);
  PlantCounters c = folded_;
  c.integrator_steps += steps;
  c.rhs_evaluations += rhs + rhs_ls;
  return c;
}

void CvodeLipm::ZeroCounters() {
  // CVODE's own counters only restart at a reinit, so start the fold at minus their value.
  const PlantCounters now = Counters();
  folded_.integrator_steps -= now.integrator_steps;
  folded_.rhs_evaluations -= now.rhs_evaluations;
  folded_.reinitialisations -= now.reinitialisations;
}

}  // namespace gaitproof::lipm
