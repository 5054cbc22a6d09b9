#include "engine/episode.h"

#include "store/record_codec.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <optional>

#include "engine/faults.h"
#include "engine/monitor_bank.h"
#include "engine/plants.h"
#include "engine/result_builder.h"
#include "engine/scenario.h"
#include "engine/seam_faults.h"
#include "engine/trace_recorder.h"
#include "engine/trigger_schedule.h"

namespace gaitproof {

nlohmann::json SampledOrigin(std::int64_t index) { return {{"kind", "sampled"}, {"index", index}}; }

EpisodeRunner::EpisodeRunner(const Campaign& campaign)
    : campaign_(campaign), plant_(MakePlant(campaign)) {}

EpisodeRunner::~EpisodeRunner() = default;

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// The pieces of one episode: made for it and dropped at its end, never shared between
/// episodes.
struct EpisodePieces {
  ControllerStep step;
  TriggerSchedule pushes;
  SeamFaults seams;
  TraceRecorder trace;
};

/// Addresses each present fault of the campaign to its channel: a push to the trigger
/// schedule, an engine channel to its seam, a plant channel to the plant; what the source
/// served goes into facts.realised.
void SetUpFaults(const Campaign& c, FaultSource& source, Plant& plant, EpisodePieces& p, EpisodeFacts& facts) {
  const std::size_t n = c.faults.size();
  const NoiseKey noise = facts.realised.noise;
  facts.realised.faults.resize(n);
  facts.present.assign(n, false);
  facts.plant_faults.assign(n, std::nullopt);
  facts.plant_slot.assign(n, 0);
  p.seams.Start(c.robot.spec.gait.step_time_s);
  for (std::size_t i = 0; i < n; ++i) {
    const FaultSpec& f = c.faults[i];
    facts.present[i] = facts.realised.faults[i].present = source.Present(i);
    if (!facts.present[i] || f.IsPush()) continue;
    if (const EngineChannel* ch = FindEngineChannel(f.channel)) {
      std::vector<double> value = source.ChannelValues(i, ch->dimension);
      facts.realised.faults[i].value = value;
      p.seams.Add(i, *ch, f.trigger.gait, ChannelFaultFor(c, i, std::move(value)),
                  RandomStream(noise.seed, noise.index, "fault/" + std::to_string(i) + "/noise"));
    } else {
      // A plant channel: one value per given component.
      std::vector<double> value = source.ChannelValues(i, 1);
      facts.realised.faults[i].value = value;
      facts.plant_faults[i] = ChannelFaultFor(c, i, std::move(value));
      plant.AddChannelFault(*facts.plant_faults[i]);
      facts.plant_slot[i] = facts.plant_fault_count++;
    }
  }
  p.pushes.Start(c, source, facts.present, facts.realised);
}

/// How the plant's state after a tick ends the episode, if it does.
bool PlantFailed(const Truth& truth, EpisodeFacts& facts) {
  if (truth.solver != SolverStatus::kOk) {
    facts.error = SolverStatusName(truth.solver);
  } else if (!AllFinite(truth.com_W) || !AllFinite(truth.com_vel_W)) {
    // A plant that lets a NaN through without flagging it is caught here.
    facts.error = "non-finite plant state";
  } else {
    return false;
  }
  facts.end = EpisodeEnd::kSolverFailure;
  return true;
}

/// Runs the control ticks until the duration, a terminal monitor, a plant failure or the
/// wall-clock budget (checked between ticks) ends the episode; facts.ticks and facts.end say
/// which.
void RunTicks(const Campaign& c, Plant& plant, Controller& controller, MonitorBank& monitors, EpisodePieces& p,
              Clock::time_point wall_start, EpisodeFacts& facts) {
  const double dt = c.controller.period_s;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(c.duration_s / dt));
  Truth observed;  // the plant's truth after the tick, with the engine's push flag
  std::int64_t& k = facts.ticks;
  for (k = 0; k < n_ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (c.episode_timeout_s > 0.0 && SecondsSince(wall_start) > c.episode_timeout_s) {
      facts.end = EpisodeEnd::kTimeout;
      return;
    }
    const Truth& truth0 = plant.GetTruth();
    Feedback fb = plant.GetFeedback();
    const bool exchanged = p.step.Observe(t, fb, truth0);
    p.pushes.Tick(t, fb, exchanged, truth0, p.step, plant);
    // Engine seam channels: what the controller reads, then what it sends.
    p.seams.ApplyToFeedback(t, truth0, fb);
    StepCommand cmd = controller.Update(fb, c.CommandAt(t));
    p.seams.ApplyToCommand(t, truth0, cmd);
    if (p.trace.on()) p.trace.AddRow(TraceTick(t, fb, cmd, truth0, p.pushes.ForceAt(t)));

    plant.Advance(cmd, dt);
    const Truth& truth = plant.GetTruth();
    observed = truth;
    observed.push_active = p.pushes.ActiveDuring(t, dt);
    const bool terminal = monitors.Observe(observed, cmd, dt);
    if (p.trace.on()) {
      monitors.RecordMargins(p.trace, k);
      p.trace.AddSignals(observed, cmd, dt);
    }
    const bool failed = PlantFailed(truth, facts);
    if (terminal && !failed) facts.end = EpisodeEnd::kTerminal;
    if (failed || terminal) {
      ++k;
      return;
    }
  }
}

}  // namespace

EpisodeResult EpisodeRunner::Run(std::int64_t index, Trace* trace) {
  EpisodeRequest request;
  request.index = index;
  return Run(request, trace);
}

EpisodeResult EpisodeRunner::Run(const EpisodeRequest& request, Trace* trace) {
  const auto wall_start = Clock::now();
  const Campaign& c = campaign_;
  const RobotSpec& spec = c.robot.spec;

  // Every value the episode would draw comes from the source: the campaign's streams for a
  // sampled episode, the caller's values for an explicit one.
  std::optional<SampledFaults> sampled;
  std::optional<ExplicitFaults> chosen;
  if (request.scenario) {
    chosen.emplace(c, *request.scenario);
  } else {
    sampled.emplace(c, request.index);
  }
  FaultSource& source = chosen ? static_cast<FaultSource&>(*chosen) : static_cast<FaultSource&>(*sampled);
  EpisodeFacts facts;
  facts.index = request.index;
  facts.origin = request.origin.is_null() ? EpisodeOrigin::Sampled(request.index)
                                          : OriginFromJson(request.origin, "episode request: origin");
  facts.realised.noise = source.Noise();

  std::unique_ptr<Controller> controller = MakeController(c.controller, spec);
  if (!monitors_) monitors_ = std::make_unique<MonitorBank>(c.requirements.set, spec, c.controller.period_s);
  monitors_->Start();
  const VelocityCommand v0 = c.CommandAt(0.0);
  const InitialState init = controller->NominalStart(v0);
  plant_->Reset(init, RandomStream(facts.realised.noise.seed, facts.realised.noise.index, "plant"));

  EpisodePieces p;
  SetUpFaults(c, source, *plant_, p, facts);
  // Counters are differences over this episode: the plant is reused across episodes.
  facts.counters_start = plant_->Counters();
  const Feedback fb = plant_->GetFeedback();
  controller->Reset(fb, v0);
  p.step.Reset(fb);
  facts.com_start = plant_->GetTruth().com_W;
  p.trace.Start(trace, c.requirements.set, spec, plant_.get());

  try {
    RunTicks(c, *plant_, *controller, *monitors_, p, wall_start, facts);
  } catch (const InputError& e) {
    // A plant that refuses what the episode gave it (a value it cannot take) ends this episode
    // only; the campaign goes on, and the row says why.
    facts.end = EpisodeEnd::kSolverFailure;
    facts.error = std::string("plant refused input: ") + e.what();
  } catch (const std::exception& e) {
    facts.end = EpisodeEnd::kSolverFailure;
    facts.error = e.what();
  }

  EpisodeResult result;
  if (facts.end == EpisodeEnd::kTimeout) {
    result = TimeoutResult(c, facts);
  } else {
    monitors_->Finish(p.trace);
    result = BuildResult(c, facts, *monitors_, p.pushes, p.step, p.seams, *plant_);
  }
  result.wall_time_s = SecondsSince(wall_start);
  return result;
}

}  // namespace gaitproof
