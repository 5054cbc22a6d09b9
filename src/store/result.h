#pragma once
/// The record of one episode, as streamed into the results store.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/monitor.h"

namespace gaitproof {

/// Episode status: "ok", "solver_failure" (the plant threw, refused an input, or produced a
/// NaN), "timeout" (the wall-clock budget was exceeded, or an isolated episode passed its hard
/// limit and was killed), "crash" (an isolated episode's worker process died: figures.error
/// names the signal; engine/isolation.h).
struct EpisodeResult {
  std::int64_t index{0};
  std::uint64_t seed{0};             ///< the campaign seed (episode i is keyed by (seed, i))
  /// Drawn parameters, deterministic. Shape:
  ///   {"pushes": [{"t_s", "duration_s", "force_N": [x, y, z], "impulse_Ns", "support",
  ///                "phase", "step"}...]}
  /// where "phase" is the time since the controller's exchange / nominal step time at the push
  /// start, "support" the controller's stance side ("right"/"left") and "step" its step count
  /// at the push start; while the plant's own exchange lags the controller's (a multibody
  /// plant's contact), "plant_support" and "plant_step" record the plant's.
  nlohmann::json params = nlohmann::json::object();
  bool fell{false};
  std::optional<double> t_fall_s;
  std::string fall_reason;
  std::string status{"ok"};
  std::int64_t steps{0};             ///< support exchanges during the episode
  double sim_time_s{0.0};            ///< simulated time reached
  bool terminated_early{false};      ///< stopped at a fall before the campaign duration
  /// Summary figures (deterministic): mean step time, mean forward speed, RMS deviation from
  /// the planned path (sagittal, lateral), solver counters...
  nlohmann::json figures = nlohmann::json::object();
  std::vector<Verdict> verdicts;     ///< one per requirement, in requirement-set order
  double wall_time_s{0.0};           ///< not deterministic: never exported
  /// Where the episode came from ({"kind": "sampled", "index": i}, or a search's record) and
  /// the scenario it ran (engine/scenario.h, as JSON): stored beside the row so that the row
  /// replays. Null in databases written before they were kept. Exported only for episodes that
  /// were not sampled (a sampled campaign's export stays as it always was).
  nlohmann::json origin;
  nlohmann::json scenario;
};

/// Deterministic JSON of a result (the `export` line): no wall time, host or path.
/// Infinite margins are written as null.
nlohmann::json ResultToJson(const EpisodeResult& r);

/// Every field of a result, wall time, origin and scenario included, with non-finite doubles
/// as strings ("inf", "-inf", "nan"), so that ResultFromWire gives back the same result bit for
/// bit (what the ranks of an MPI search send each other).
nlohmann::json ResultToWire(const EpisodeResult& r);
EpisodeResult ResultFromWire(const nlohmann::json& j);

}  // namespace gaitproof
