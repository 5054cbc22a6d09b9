// Google Benchmark: the cost of one controller update (docs/controller.md §5, five compensation
// parameters per control cycle) at the GTX-III defaults, for both controller kinds, plus the
// pure capture-step law on its own. Speed is measured here, never asserted in tests.
#include <benchmark/benchmark.h>

#include <memory>

#include "control/capture_step.h"
#include "control/controller.h"
#include "control/nominal_gait.h"
#include "core/lipm.h"
#include "core/robot_spec.h"

namespace {

using namespace gaitproof;

// The TV-4 point of the nominal orbit (0.3 s into a right-support step at v = (0.0625, 0)),
// with a small lateral disturbance so that the clamps and t_loc do real work.
Feedback DisturbedFeedback(const Controller& c, const VelocityCommand& v, double t_s) {
  const GaitParameters g = DeriveGait(RobotSpec{});
  const InitialState s0 = c.NominalStart(v);
  const lipm::AxisState x = lipm::Propagate({s0.com_A.x(), s0.com_vel_A.x()}, 0.0, g.C, t_s);
  const lipm::AxisState y = lipm::Propagate({s0.com_A.y(), s0.com_vel_A.y()}, 0.0, g.C, t_s);
  Feedback fb;
  fb.t_s = t_s;
  fb.support = s0.support;
  fb.com_A = Vec2(x.x, y.x);
  fb.com_vel_A = Vec2(x.v, y.v + 0.15);
  return fb;
}

void BM_ControllerUpdate(benchmark::State& state, const char* kind) {
  ControllerOptions options;
  options.kind = kind;
  std::unique_ptr<Controller> c = MakeController(options, RobotSpec{});
  VelocityCommand v;
  v.vx_mps = 0.0625;
  Feedback start;
  const InitialState s0 = c->NominalStart(v);
  start.com_A = s0.com_A;
  start.com_vel_A = s0.com_vel_A;
  c->Reset(start, v);
  const Feedback fb = DisturbedFeedback(*c, v, 0.3);
  for (auto _ : state) {
    StepCommand cmd = c->Update(fb, v);
    benchmark::DoNotOptimize(cmd);
  }
}
BENCHMARK_CAPTURE(BM_ControllerUpdate, capture_step, "capture_step");
BENCHMARK_CAPTURE(BM_ControllerUpdate, open_loop, "open_loop");

void BM_ComputeCaptureStep(benchmark::State& state) {
  const control::ControlParams p = control::MakeControlParams(RobotSpec{}, 0.008);
  VelocityCommand v;
  v.vx_mps = 0.0625;
  control::ControlInput in;
  in.com_A = control::NominalStartState(p.gait, v, Side::kRight);
  in.com_A.x = lipm::Propagate(in.com_A.x, 0.0, p.gait.C, 0.3);
  in.com_A.y = lipm::Propagate(in.com_A.y, 0.0, p.gait.C, 0.3);
  in.com_A.y.v += 0.15;
  in.nominal_remaining_s = 0.5;
  in.t_elapsed_s = 0.3;
  in.v = v;
  const control::StepOutputs prev = control::NominalOutputs(p, v, Side::kRight, 0.5);
  for (auto _ : state) {
    control::StepOutputs out = control::ComputeCaptureStep(p, in, prev);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ComputeCaptureStep);

}  // namespace

BENCHMARK_MAIN();
