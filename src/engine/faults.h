#pragma once
/// The engine's side of fault injection: the seam channels the engine owns for every plant,
/// validation of a campaign's faults against the channels, the per-episode draws, and the
/// campaign-level record of which faults took effect.
///
/// Engine channels, applied in the episode loop between plant and controller:
///   feedback.com   4: (c_x, c_y, ċ_x, ċ_y) of the COM estimate the controller reads, in {W}
///                     [m, m/s] (converted from and back to the current support frame {A}, so a
///                     delayed or stuck estimate stays a point in the world across exchanges)
///   command.zmp    2: the commanded ZMP offset (x, y) in {A} [m]
///   command.step   3: the commanded next foothold (L_x, L_y) in {A} [m] and yaw ψ [rad]
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/plant.h"
#include "engine/campaign.h"

namespace gaitproof {

class ResultStore;

/// Where in the loop an engine channel acts: the feedback the controller reads, or the
/// command it sends (its ZMP offset or its next foothold).
enum class Seam { kFeedbackCom, kCommandZmp, kCommandStep };

struct EngineChannel {
  std::string name;
  std::size_t dimension;
  std::string components;  ///< what the components are, for messages
  Seam seam;
};

/// The engine's seam channels, in order.
const std::vector<EngineChannel>& EngineChannels();
/// The engine channel named `name`, or nullptr.
const EngineChannel* FindEngineChannel(const std::string& name);

/// The largest push a campaign may give, in body weights of its robot (|F| <= 20 m·g; see
/// ValidatePush in faults.cc).
constexpr double kMaxPushBodyWeights = 20.0;

/// Validates every fault of `c` (channel declared by the plant or the engine, type the channel
/// takes, the type's parameters and nothing else, trigger form). Throws InputError naming
/// `origin` and the key. Plant channels are probed with Plant::AddChannelFault on `probe`, a
/// plant made for the purpose (it keeps the faults), so a type the plant does not take is
/// refused before the run.
void ValidateFaults(const Campaign& c, const std::string& origin, Plant& probe);

/// Fault `i`'s ChannelFault with the parameters `value`: window [at_s | from_s, until_s).
ChannelFault ChannelFaultFor(const Campaign& c, std::size_t i, std::vector<double> value);

/// Fault `i`'s parameters for episode `index`, drawn from (seed, index, "fault/<i>/params")
/// (SampledFaults::ChannelValues). `dimension` is the engine channel's; for a plant channel
/// pass 1: a single value is passed as one value and a list as its values, and the plant
/// interprets them.
ChannelFault DrawChannelFault(const Campaign& c, std::size_t i, std::int64_t index, std::size_t dimension);

/// Per fault, over the episodes stored: present, effective, largest effect; and "ineffective",
/// the keys ("faults[i]: <channel> <type>") of faults that never took effect in any episode.
/// Stored in run_info under "fault_coverage".
nlohmann::json FaultCoverage(const Campaign& c, const ResultStore& store);
nlohmann::json RecordFaultCoverage(const Campaign& c, ResultStore& store);

}  // namespace gaitproof
