#pragma once
/// One episode (architecture.md, "One episode"):
///
///   plant.Reset(nominal start, episode stream)
///   every control period:
///     feedback = plant.GetFeedback()
///     triggers → pushes on the plant (drawn from the episode's stream per fault occurrence)
///     command  = controller.Update(feedback, velocity command)
///     plant.Advance(command, period)
///     monitors observe plant.GetTruth()
///   → EpisodeResult
///
/// An episode is a pure function of (resolved campaign, index): every random number comes from
/// RandomStream(seed, index, purpose). A runner owns one plant and is used by one thread.
#include <cstdint>
#include <memory>

#include "core/plant.h"
#include "engine/campaign.h"
#include "store/result.h"
#include "store/trace.h"

namespace gaitproof {

class EpisodeRunner {
 public:
  explicit EpisodeRunner(const Campaign& campaign);
  ~EpisodeRunner();

  /// Runs episode `index`. With `trace` non-null, one row per control tick is appended (the
  /// columns of store/trace.h). Never throws for numerical trouble in the plant: that is the
  /// episode's status.
  EpisodeResult Run(std::int64_t index, Trace* trace = nullptr);

  const Campaign& campaign() const { return campaign_; }

 private:
  const Campaign& campaign_;
  std::unique_ptr<Plant> plant_;
};

/// The trace column names, in order. A trace then has one column per requirement of the
/// campaign, MarginColumn(id), in the order of the requirement set: the monitor's margin at the
/// end of the tick (NaN where undefined), whose minimum is the verdict's worst_margin.
const std::vector<std::string>& TraceColumns();
std::string MarginColumn(const std::string& requirement_id);

}  // namespace gaitproof
