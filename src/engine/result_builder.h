#pragma once
/// An episode's result from what its pieces saw (docs/architecture.md §2): the verdicts (and
/// from the fall monitors' the fall), the pushes it gave, one evidence entry per fault of the
/// campaign, the summary figures and the status; or, for an episode over its wall-clock budget,
/// the row that is the same whenever it times out.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/plant.h"
#include "engine/campaign.h"
#include "engine/scenario.h"
#include "store/result.h"

namespace gaitproof {

class ControllerStep;   // engine/trigger_schedule.h
class TriggerSchedule;  // engine/trigger_schedule.h
class SeamFaults;       // engine/seam_faults.h
class MonitorBank;      // engine/monitor_bank.h

/// How the tick loop ended.
enum class EpisodeEnd {
  kRan,            ///< every tick of the duration ran
  kTerminal,       ///< a monitor latched a terminal condition (a fall)
  kSolverFailure,  ///< the plant threw, refused an input, or produced a NaN (`error` says which)
  kTimeout,        ///< the wall-clock budget ran out
};

/// What an episode's result is made of besides its pieces.
struct EpisodeFacts {
  std::int64_t index{0};
  std::optional<EpisodeOrigin> origin;  ///< the request's (EpisodeOrigin::Sampled when it gave none)
  Scenario realised;           ///< what the fault source served, in the order it was asked
  std::vector<bool> present;   ///< per fault of the campaign
  /// Per fault: the plant-channel fault added to the plant, and its slot (the order of the
  /// AddChannelFault calls, as Plant::Evidence numbers them); plant_fault_count slots in all.
  std::vector<std::optional<ChannelFault>> plant_faults;
  std::vector<std::size_t> plant_slot;
  std::size_t plant_fault_count{0};
  PlantCounters counters_start;  ///< the plant's counters at the start (it is reused across episodes)
  Vec3 com_start{0.0, 0.0, 0.0};
  std::int64_t ticks{0};       ///< ticks run
  EpisodeEnd end{EpisodeEnd::kRan};
  std::string error;           ///< kSolverFailure: why
};

/// The result of an episode that ran to its end (every state but kTimeout), `plant` as the
/// episode left it. The wall time is the caller's to set.
EpisodeResult BuildResult(const Campaign& c, const EpisodeFacts& facts, const MonitorBank& monitors,
                          const TriggerSchedule& pushes, const ControllerStep& step, const SeamFaults& seams,
                          const Plant& plant);
/// The result of an episode over its wall-clock budget: nothing of the partial run is kept,
/// so the row is the same whenever the episode times out.
EpisodeResult TimeoutResult(const Campaign& c, const EpisodeFacts& facts);

}  // namespace gaitproof
