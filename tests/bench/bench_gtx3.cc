// Real-time factor of the GTX-III plant: a 20 s walking episode with pushes, with the
// unchanged controller, on one core. Counter "rtf" = simulated seconds per wall second.
// Variants: the robot spec as shipped (semi-implicit stepper, joint-space armature) and the
// Simbody CPodes configurations it replaced (no armature; geared-rotor armature, the reference).
// Needs gaitproof_plant_gtx3 and gaitproof_control linked (see tests/bench/CMakeLists.txt).
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "control/controller.h"
#include "core/random.h"
#include "core/robot_spec.h"
#include "plants/gtx3/gtx3_plant.h"

namespace {

constexpr double kEpisode_s = 20.0;
constexpr double kFirstPush_s = 1.6;      // one push per gait cycle from here
constexpr double kPushDuration_s = 0.05;
constexpr double kPushAmplitude_N = 10.0;

void BM_Gtx3WalkWithPushes(benchmark::State& state, const char* method, const char* armature) {
  using namespace gaitproof;
  Gtx3RobotSpec spec = LoadGtx3RobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
  if (method != nullptr) spec.multibody.integrator.method = method;
  if (armature != nullptr) spec.multibody.servo.armature_model = armature;
  auto plant = MakeGtx3Plant(spec, GAITPROOF_SOURCE_DIR);
  ControllerOptions opt;
  auto ctrl = MakeController(opt, spec);
  VelocityCommand v;
  v.vx_mps = 0.0625;
  double simulated = 0.0, wall = 0.0;
  std::uint64_t episode = 0;
  for (auto _ : state) {
    RandomStream rng(2025, episode++, "bench/gtx3");
    plant->Reset(ctrl->NominalStart(v), rng.Derive("plant"));
    RandomStream push_rng = rng.Derive("push");
    for (double t = kFirstPush_s; t < kEpisode_s; t += 2.0 * spec.gait.step_time_s) {
      Push p;
      p.t_start_s = t;
      p.duration_s = kPushDuration_s;
      p.force_W = Vec3(push_rng.Uniform(-kPushAmplitude_N, kPushAmplitude_N),
                       push_rng.Uniform(-kPushAmplitude_N, kPushAmplitude_N),
                       push_rng.Uniform(-kPushAmplitude_N, kPushAmplitude_N));
      plant->AddPush(p);
    }
    Feedback fb = plant->GetFeedback();
    ctrl->Reset(fb, v);
    const auto t0 = std::chrono::steady_clock::now();
    const int n = static_cast<int>(kEpisode_s / opt.period_s);
    for (int k = 0; k < n; ++k) {
      plant->Advance(ctrl->Update(fb, v), opt.period_s);
      fb = plant->GetFeedback();
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += kEpisode_s;
    benchmark::DoNotOptimize(fb);
  }
  state.counters["rtf"] = simulated / wall;
  state.counters["steps_per_s"] = static_cast<double>(plant->Counters().integrator_steps) / kEpisode_s;
}
BENCHMARK_CAPTURE(BM_Gtx3WalkWithPushes, spec, nullptr, nullptr)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Gtx3WalkWithPushes, cpodes_none, "cpodes", "none")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Gtx3WalkWithPushes, cpodes_geared_rotor, "cpodes", "geared_rotor")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
