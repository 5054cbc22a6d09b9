// ARKODE ERKStep as the LIPM's SegmentIntegrator (segment_integrator.h).
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <string>

#include "core/error.h"
#include "plants/lipm/segment_integrator.h"

namespace gaitproof::lipm {
namespace {

constexpr sunindextype kStateSize = 4;  // (c_x − p_x, c_y − p_y, ċ_x, ċ_y)

class ErkLipm final : public SegmentIntegrator {
 public:
  explicit ErkLipm(const LipmOptions& options) {
    if (SUNContext_Create(nullptr, &context_) != 0 || context_ == nullptr)
      throw RuntimeFailure("SUNContext_Create failed");
    y_ = N_VNew_Serial(kStateSize, context_);
    if (y_ == nullptr) throw RuntimeFailure("N_VNew_Serial failed");
    N_VConst(0.0, y_);
    erk_ = ERKStepCreate(SegmentRhs, 0.0, y_, context_);
    if (erk_ == nullptr) throw RuntimeFailure("ERKStepCreate failed");
    Check(ERKStepSetErrHandlerFn(erk_, SilentErrorHandler, nullptr), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetTableNum(erk_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    Check(ERKStepSStolerances(erk_, options.rtol, options.atol), "ERKStepSStolerances");
    Check(ERKStepSetUserData(erk_, &inputs_), "ERKStepSetUserData");
    Check(ERKStepSetMaxNumSteps(erk_, options.max_steps_per_segment), "ERKStepSetMaxNumSteps");
    base_ = Raw();
  }
  ~ErkLipm() override {
    if (erk_ != nullptr) ERKStepFree(&erk_);
    if (y_ != nullptr) N_VDestroy(y_);
    if (context_ != nullptr) SUNContext_Free(&context_);
  }
  ErkLipm(const ErkLipm&) = delete;
  ErkLipm& operator=(const ErkLipm&) = delete;

  void Restart(const Vec2& c_W, const Vec2& v_W, const SegmentInputs& inputs,
               bool /*continues*/) override {
    Fold();
    folded_.reinitialisations += 1;
    inputs_ = inputs;
    PackSegmentState(c_W, v_W, inputs, y_);
    t_local_s_ = 0.0;
    ERKStepReInit(erk_, SegmentRhs, 0.0, y_);
    base_ = Raw();
    first_after_restart_ = true;
  }

  bool Integrate(double h_s, Vec2* c_W, Vec2* v_W) override {
    // The whole segment as the first trial step: the error test shortens it when needed.
    if (first_after_restart_ && ERKStepSetInitStep(erk_, h_s) < 0) return false;
    first_after_restart_ = false;
    const realtype t_stop = t_local_s_ + h_s;
    if (ERKStepSetStopTime(erk_, t_stop) < 0) return false;
    realtype t_reached = t_local_s_;
    if (ERKStepEvolve(erk_, t_stop, y_, &t_reached, ARK_NORMAL) < 0) return false;
    t_local_s_ = t_stop;
    const realtype* y = N_VGetArrayPointer(y_);
    *c_W = Vec2(y[0], y[1]) + inputs_.pivot_W;
    *v_W = Vec2(y[2], y[3]);
    return true;
  }

  PlantCounters Counters() const override {
    const PlantCounters now = Raw();
    PlantCounters c = folded_;
    c.integrator_steps += now.integrator_steps - base_.integrator_steps;
    c.rhs_evaluations += now.rhs_evaluations - base_.rhs_evaluations;
    return c;
  }

  void ZeroCounters() override {
    folded_ = PlantCounters{};
    base_ = Raw();
  }

 private:
  void Check(int flag, const char* what) const {
    if (flag < 0)
      throw RuntimeFailure(std::string("ARKODE set-up: ") + what + " returned " +
                           std::to_string(flag));
  }
  // ARKODE's counters as they stand (whether a reinit zeroes them is not relied upon).
  PlantCounters Raw() const {
    long int steps = 0, rhs = 0;
    ERKStepGetNumSteps(erk_, &steps);
    ERKStepGetNumRhsEvals(erk_, &rhs);
    PlantCounters c;
    c.integrator_steps = steps;
    c.rhs_evaluations = rhs;
    return c;
  }
  void Fold() {
    const PlantCounters now = Raw();
    folded_.integrator_steps += now.integrator_steps - base_.integrator_steps;
    folded_.rhs_evaluations += now.rhs_evaluations - base_.rhs_evaluations;
  }

  SUNContext context_{nullptr};
  N_Vector y_{nullptr};
  void* erk_{nullptr};
  SegmentInputs inputs_;             // read by the RHS through user data
  double t_local_s_{0.0};            // ARKODE's time, from the last reinit
  bool first_after_restart_{true};
  PlantCounters base_;               // ARKODE's counters at the last reinit
  PlantCounters folded_;             // work before the last reinit
};

}  // namespace

std::unique_ptr<SegmentIntegrator> MakeErkIntegrator(const LipmOptions& options) {
  return std::make_unique<ErkLipm>(options);
}

}  // namespace gaitproof::lipm
