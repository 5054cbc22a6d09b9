#pragma once
/// One episode (docs/architecture.md §2):
///
///   plant.Reset(nominal start, episode stream)
///   every control period:
///     feedback = plant.GetFeedback()
///     triggers → pushes on the plant (values asked of the episode's fault source)
///     command  = controller.Update(feedback, velocity command)
///     plant.Advance(command, period)
///     monitors observe plant.GetTruth()
///   → EpisodeResult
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

namespace gaitproof {

struct CompiledRequirementSet;  // monitors/registry.h
class StlRequirementGroup;     // monitors/stl_requirement.h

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
  std::unique_ptr<CompiledRequirementSet> compiled_;  // the set's formulas, at the first Run
  std::unique_ptr<StlRequirementGroup> formulas_;     // their monitors, reset at every Run
};

/// The trace column names, in order. A trace then has one column per requirement of the
/// campaign, MarginColumn(id), in the order of the requirement set: the monitor's margin at the
/// end of the tick (NaN where undefined), whose minimum is the verdict's worst_margin.
const std::vector<std::string>& TraceColumns();
std::string MarginColumn(const std::string& requirement_id);
/// The formula signals (monitors/stl_signals.h), which a trace carries as its last columns.
const std::vector<stl::Signal>& FormulaSignals();

}  // namespace gaitproof
