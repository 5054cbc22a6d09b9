#include "engine/result_builder.h"

#include <cmath>
#include <utility>

#include "engine/monitor_bank.h"
#include "engine/seam_faults.h"
#include "engine/trigger_schedule.h"

namespace gaitproof {
namespace {

PushRecord ToRecord(const FiredPush& p) {
  const Vec3& F = p.values.force_W;
  PushRecord entry;
  entry.fault = p.fault;
  entry.t_s = p.t_s;
  entry.duration_s = p.values.duration_s;
  entry.force_N = {F.x(), F.y(), F.z()};
  entry.impulse_Ns = p.impulse_Ns;
  entry.support = SideName(p.support);
  entry.phase = p.phase;
  entry.step = p.step;
  if (!p.plant_agrees) {
    entry.plant_support = SideName(p.plant_support);
    entry.plant_step = p.plant_step;
  }
  if (p.values.profile != "rect") entry.profile = p.values.profile;
  entry.envelope_k = p.values.envelope_k;
  return entry;
}

/// Evidence, one entry per fault of the campaign: when it became active and how far it moved
/// its signal (pushes: the force they applied [N]; channels: max |faulted − clean|).
std::vector<FaultRecord> FaultRecords(const Campaign& c, const EpisodeFacts& facts, double sim_time_s,
                                      const TriggerSchedule& pushes, const SeamFaults& seams, const Plant& plant) {
  const std::vector<FaultEvidence> plant_evidence =
      facts.plant_fault_count ? plant.Evidence() : std::vector<FaultEvidence>{};
  std::vector<FaultRecord> evidence;
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const FaultSpec& f = c.faults[i];
    const bool present = facts.present[i];
    FaultRecord e;
    e.fault = i;
    e.channel = f.channel;
    e.type = f.TypeName();
    e.present = present;
    std::optional<double> t_open, t_active;
    double effect = 0.0;
    const FaultSignal* signal = seams.Signal(i);
    const std::optional<ChannelFault>& plant_fault = facts.plant_faults[i];
    if (present && f.IsPush()) {
      t_open = t_active = pushes.evidence()[i].t_first_s;
      effect = pushes.evidence()[i].max_force_N;
    } else if (signal) {
      e.value = signal->fault().value;
      t_open = signal->t_open_s();
      t_active = signal->evidence().t_active_s;
      effect = signal->evidence().max_abs_effect;
    } else if (plant_fault) {
      e.value = plant_fault->value;
      if (plant_fault->t_start_s < sim_time_s) t_open = plant_fault->t_start_s;
      for (const auto& pe : plant_evidence)
        if (pe.fault_index == facts.plant_slot[i]) {
          t_active = pe.t_active_s;
          effect = pe.max_abs_effect;
        }
    }
    e.t_open_s = t_open;
    e.t_active_s = t_active;
    e.max_abs_effect = effect;
    evidence.push_back(std::move(e));
  }
  return evidence;
}

EpisodeFigures Figures(const EpisodeFacts& facts, double sim_time_s, const ControllerStep& step, const Plant& plant) {
  const Truth& truth = plant.GetTruth();
  const std::vector<double>& exchange_times = step.exchange_times();
  EpisodeFigures fig;
  fig.measured = true;
  if (exchange_times.size() >= 2)
    fig.mean_step_time_s = (exchange_times.back() - exchange_times.front()) /
                           static_cast<double>(exchange_times.size() - 1);
  const Vec3 d = truth.com_W - facts.com_start;
  fig.com_displacement_W_m = {d.x(), d.y()};
  fig.mean_speed_mps = sim_time_s > 0 ? std::hypot(d.x(), d.y()) / sim_time_s : 0.0;
  fig.heading_change_rad = truth.SupportFoot().pose.yaw_rad;
  const PlantCounters pc = plant.Counters();
  fig.integrator_steps = pc.integrator_steps - facts.counters_start.integrator_steps;
  fig.rhs_evaluations = pc.rhs_evaluations - facts.counters_start.rhs_evaluations;
  if (!facts.error.empty()) fig.error = facts.error;
  return fig;
}

}  // namespace

EpisodeResult BuildResult(const Campaign& c, const EpisodeFacts& facts, const MonitorBank& monitors,
                          const TriggerSchedule& pushes, const ControllerStep& step, const SeamFaults& seams,
                          const Plant& plant) {
  const auto n_ticks = static_cast<std::int64_t>(std::llround(c.duration_s / c.controller.period_s));
  EpisodeResult result;
  result.index = facts.index;
  result.seed = c.seed;
  result.origin = facts.origin;
  if (facts.end == EpisodeEnd::kSolverFailure) result.status = EpisodeStatus::kSolverFailure;
  result.sim_time_s = static_cast<double>(facts.ticks) * c.controller.period_s;
  result.terminated_early = facts.end != EpisodeEnd::kRan && facts.ticks < n_ticks;
  result.steps = plant.GetTruth().step_count;
  for (const Monitor* m : monitors.monitors()) {
    Verdict v = m->GetVerdict();
    if (m->DetectsFall() && !v.passed && !result.fell) {
      result.fell = true;
      result.t_fall_s = v.first_violation_s;
      result.fall_reason = v.reason;
    }
    result.verdicts.push_back(std::move(v));
  }
  result.params.drawn = true;
  for (const FiredPush& p : pushes.records()) result.params.pushes.push_back(ToRecord(p));
  result.scenario = ScenarioToJson(facts.realised);
  if (!c.faults.empty()) result.params.faults = FaultRecords(c, facts, result.sim_time_s, pushes, seams, plant);
  result.figures = Figures(facts, result.sim_time_s, step, plant);
  return result;
}

EpisodeResult TimeoutResult(const Campaign& c, const EpisodeFacts& facts) {
  EpisodeResult out;
  out.index = facts.index;
  out.seed = c.seed;
  out.status = EpisodeStatus::kTimeout;
  out.origin = facts.origin;
  out.scenario = ScenarioToJson(facts.realised);
  out.figures.error = "wall-clock budget episode_timeout_s = " + std::to_string(c.episode_timeout_s) + " s exceeded";
  return out;
}

}  // namespace gaitproof
