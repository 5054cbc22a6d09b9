// LIPM plant cost per simulated second (plants/lipm/lipm_plant.h), CVODE variants against the
// closed form, with a ZMP that changes on every 8 ms control tick (so CVODE reinitialises on
// every tick, as in a campaign). One benchmark iteration is one simulated second; episodes of
// 20 s are restarted with Reset as a campaign would. Reported time per iteration is therefore
// the cost per simulated second; the counters are CVODE work per simulated second.
//
//   ./bench_lipm --benchmark_min_time=1
//
// Measured (Release, g++ 12, SUNDIALS 6.4.1, the 2-core campaign machine under load from other
// builds; CPU time per simulated second, wall time was about 2x under that load). Per-segment
// error: worst |CVODE − closed form restarted at each 8 ms tick| of the standing run in
// tests/plants/lipm (walking runs: cvode 1.1e-10 m, arkode_erk 2.1e-13 m).
//
//   variant                                   µs/sim-s  steps/s  RHS/s   error [m]
//   closed_form                                   18-25      125      0   (exact)
//   cvode defaults (adams fp rtol 1e-9, reuse,     1008     1362   1824   4.7e-11
//     nlscoef 0.5)
//   adams fp rtol 1e-8                             1013     1312   1971   1.8e-10 (1.2e-9 at
//                                                                          a 0.1 m lean: fails)
//   adams fp rtol 1e-10                            1241     1623   2238   1.7e-12
//   adams fp, no step reuse                        1088     1375   2122   4.7e-11
//   adams fp, nlscoef 0.1 (CVODE's default)        1183     1296   2626   1.8e-11
//   adams fp, max_order 3                           962     1368   1829   (same as defaults)
//   adams newton/dense                             1491     1276   2118   1.6e-11
//   bdf newton/dense (rtol 1e-9)                   2534     2753   3312   6.2e-11
//   arkode_erk (Dormand–Prince 5(4), rtol 1e-9)     186      125   1000   7.4e-14
//   loop with the open-loop controller: closed_form 40, cvode 1113 (28x), arkode_erk 211 (5.3x)
//
// Campaign arithmetic (10,000 episodes x 20 s = 2e5 simulated seconds, 2 cores): the cvode loop
// needs about 223 CPU-s (~110 s wall), arkode_erk about 42 CPU-s (~21 s), closed_form about
// 8 CPU-s. CVODE restarts at order 1 after every reinit and then needs ~11 steps per 8 ms tick
// at 1e-9 m; each step costs ~0.75 µs of vector-operation overhead for four states.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/robot_spec.h"
#include "plants/lipm/lipm_plant.h"

namespace {

using namespace gaitproof;

constexpr double kPeriodS = 0.008;        // campaign control period
constexpr int kTicksPerSecond = 125;      // 1 s / 8 ms
constexpr int kSecondsPerEpisode = 20;

RobotSpec Spec() { return LoadRobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml"); }

struct Variant {
  const char* label;
  LipmOptions options;
};

std::vector<Variant> Variants() {
  std::vector<Variant> v;
  auto add = [&](const char* label, auto edit) {
    LipmOptions o;
    edit(o);
    v.push_back({label, o});
  };
  add("closed_form", [](LipmOptions& o) { o.integrator = "closed_form"; });
  // The CVODE variants below edit CVODE's defaults; the plant's default integrator is ARKODE.
  auto cvode = [&](const char* label, auto edit) {
    add(label, [edit](LipmOptions& o) {
      o.integrator = "cvode";
      edit(o);
    });
  };
  cvode("cvode defaults (adams fixed-point rtol 1e-9 reuse nlscoef 0.5)", [](LipmOptions&) {});
  cvode("adams fixed-point rtol 1e-8", [](LipmOptions& o) { o.rtol = 1e-8; o.atol = 1e-10; });
  cvode("adams fixed-point rtol 1e-10", [](LipmOptions& o) { o.rtol = 1e-10; o.atol = 1e-12; });
  cvode("adams fixed-point no step reuse", [](LipmOptions& o) { o.reuse_step_size = false; });
  cvode("adams fixed-point nlscoef 0.1 (CVODE default)",
      [](LipmOptions& o) { o.nonlinear_convergence_coef = 0.1; });
  cvode("adams fixed-point max_order 3", [](LipmOptions& o) { o.max_order = 3; });
  cvode("adams newton/dense", [](LipmOptions& o) { o.nonlinear_solver = "newton"; });
  cvode("bdf newton/dense", [](LipmOptions& o) {
    o.cvode_method = "bdf";
    o.nonlinear_solver = "newton";
    o.max_order = 5;
  });
  add("arkode_erk defaults (dormand-prince 5(4), rtol 1e-9)", [](LipmOptions&) {});
  return v;
}

// Standing on one foot with a new ZMP every tick: p = 1.5 ξ + a small deterministic
// perturbation (bounded state, pivot inside the sole).
struct StandingLaw {
  double omega;
  unsigned seed{12345u};
  StepCommand Update(const Feedback& fb) {
    seed = seed * 1664525u + 1013904223u;
    const double u = static_cast<double>(seed >> 8) / 16777216.0 * 2.0 - 1.0;
    const Vec2 xi = fb.com_A + fb.com_vel_A / omega;
    StepCommand c;
    c.support = fb.support;
    c.time_to_touchdown_s = 1e3;
    c.zmp_A = Vec2(std::clamp(1.5 * xi.x() + 0.005 * u, -0.03, 0.03),
                   std::clamp(1.5 * xi.y() - 0.005 * u, -0.03, 0.03));
    return c;
  }
};

// CVODE work per simulated second, summed over the episodes run.
void ReportWork(benchmark::State& state, const PlantCounters& total, std::int64_t seconds) {
  const double s = static_cast<double>(std::max<std::int64_t>(seconds, 1));
  state.counters["steps_per_sim_s"] = static_cast<double>(total.integrator_steps) / s;
  state.counters["rhs_per_sim_s"] = static_cast<double>(total.rhs_evaluations) / s;
  state.counters["reinits_per_sim_s"] = static_cast<double>(total.reinitialisations) / s;
}

void Accumulate(PlantCounters* total, const PlantCounters& episode) {
  total->integrator_steps += episode.integrator_steps;
  total->rhs_evaluations += episode.rhs_evaluations;
  total->reinitialisations += episode.reinitialisations;
}

void BM_LipmPlantStanding(benchmark::State& state) {
  const RobotSpec spec = Spec();
  const Variant variant = Variants()[static_cast<std::size_t>(state.range(0))];
  auto plant = MakeLipmPlant(spec, variant.options);
  const double omega = std::sqrt(spec.gravity_mps2 / spec.com_height_m);
  InitialState init;
  init.com_A = Vec2(0.01, 0.02);
  init.com_vel_A = Vec2(0.05, -0.1);
  StandingLaw law{omega};
  std::int64_t second = 0;
  PlantCounters total;
  for (auto _ : state) {
    if (second % kSecondsPerEpisode == 0) {
      if (second > 0) Accumulate(&total, plant->Counters());  // counters are per episode
      plant->Reset(init, RandomStream());
      law = StandingLaw{omega};
    }
    for (int k = 0; k < kTicksPerSecond; ++k)
      plant->Advance(law.Update(plant->GetFeedback()), kPeriodS);
    ++second;
  }
  Accumulate(&total, plant->Counters());
  ReportWork(state, total, second);
  state.SetLabel(variant.label);
  if (plant->GetTruth().solver != SolverStatus::kOk) state.SkipWithError("solver failure");
}
BENCHMARK(BM_LipmPlantStanding)->DenseRange(0, 9)->Unit(benchmark::kMicrosecond);

// The whole control loop with the paper's open-loop (Section 2) walk at 0.0625 m/s: controller
// plus plant, so "closed_form" here is the closed-form loop that CVODE is held against.
void BM_LipmWalkingLoop(benchmark::State& state) {
  const RobotSpec spec = Spec();
  LipmOptions options;
  const char* integrators[] = {"closed_form", "cvode", "arkode_erk"};
  options.integrator = integrators[state.range(0)];
  auto plant = MakeLipmPlant(spec, options);
  ControllerOptions co;
  co.kind = "open_loop";
  auto controller = MakeController(co, spec);
  const VelocityCommand v{0.0625, 0.0, 0.0};
  std::int64_t second = 0;
  PlantCounters total;
  for (auto _ : state) {
    if (second % kSecondsPerEpisode == 0) {
      if (second > 0) Accumulate(&total, plant->Counters());
      plant->Reset(controller->NominalStart(v), RandomStream());
      controller->Reset(plant->GetFeedback(), v);
    }
    for (int k = 0; k < kTicksPerSecond; ++k)
      plant->Advance(controller->Update(plant->GetFeedback(), v), kPeriodS);
    ++second;
  }
  Accumulate(&total, plant->Counters());
  ReportWork(state, total, second);
  state.SetLabel(options.integrator + " + open-loop controller");
  if (plant->GetTruth().solver != SolverStatus::kOk) state.SkipWithError("solver failure");
}
BENCHMARK(BM_LipmWalkingLoop)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
