#pragma once
/// One episode (docs/architecture.md §2):
///
///   plant.Reset(nominal start, episode stream)
///   faults addressed to their channels
///   every control period:
///     feedback = plant.GetFeedback()
///     triggers → pushes on the plant (values asked of the episode's fault source)
///     feedback.com faults on the feedback
///     command  = controller.Update(feedback, velocity command)
///     command.zmp / command.step faults on the command
///     plant.Advance(command, period)
///     monitors observe plant.GetTruth()
///   → EpisodeResult
///
/// Run orchestrates the pieces, each with one job: the trigger schedule
/// (engine/trigger_schedule.h), the seam faults (engine/seam_faults.h), the trace recorder
/// (engine/trace_recorder.h), the monitor bank (engine/monitor_bank.h) and the result builder
/// (engine/result_builder.h).
///
/// An episode is a pure function of (resolved campaign, index): every random number comes from
/// RandomStream(seed, index, purpose), asked of a FaultSource (engine/scenario.h), so the same
/// loop runs chosen scenarios as well. A runner owns one plant and is used by one thread.
#include <cstdint>
#include <memory>

#include <optional>

#include "core/plant.h"
#include "stl/stl.h"
#include "engine/campaign.h"
#include "engine/scenario.h"
#include "store/result.h"
#include "store/trace.h"
#include "engine/trace_recorder.h"  // TraceColumns, MarginColumn, FormulaSignals

namespace gaitproof {

class MonitorBank;  // engine/monitor_bank.h

/// One episode to run: a sampled index of the campaign, or an explicit scenario.
struct EpisodeRequest {
  /// Sampled: the campaign's episode index (its draws come from (seed, index)). Explicit: the
  /// row's index in the database it is written to (the scenario holds every value).
  std::int64_t index{0};
  /// Absent: sampled. Present: must have passed ValidateScenario for the runner's campaign.
  std::optional<Scenario> scenario;
  /// Where the episode came from, stored with its row: {"kind": "sampled", "index": i} when
  /// null, else the chooser's record, e.g. {"kind": "envelope", "direction_deg": 90, ...}.
  nlohmann::json origin;
};

/// {"kind": "sampled", "index": index}.
nlohmann::json SampledOrigin(std::int64_t index);

class EpisodeRunner {
 public:
  explicit EpisodeRunner(const Campaign& campaign);
  ~EpisodeRunner();

  /// Runs episode `index`. With `trace` non-null, one row per control tick is appended (the
  /// columns of store/trace.h). Never throws for numerical trouble in the plant: that is the
  /// episode's status.
  EpisodeResult Run(std::int64_t index, Trace* trace = nullptr);
  /// Runs one request. The result carries the request's origin and the realised scenario
  /// (what the fault source served), from which the same row replays as an explicit scenario.
  /// A plant that throws (InputError included) or produces a NaN ends only this episode, with
  /// status solver_failure and the reason in figures.error.
  EpisodeResult Run(const EpisodeRequest& request, Trace* trace = nullptr);

  const Campaign& campaign() const { return campaign_; }

 private:
  const Campaign& campaign_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<MonitorBank> monitors_;  // made at the first Run (formulas compiled), started at every Run
};

}  // namespace gaitproof
