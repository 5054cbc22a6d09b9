#pragma once
/// The record of one episode, as streamed into the results store. Typed: its JSON and SQLite
/// text (the `export` line, the `episodes` and `scenarios` columns, the wire between processes)
/// is written and read by one codec, store/record_codec.h.
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/monitor.h"

namespace gaitproof {

/// How an episode ended. Stored as "ok", "solver_failure" (the plant threw, refused an input,
/// or produced a NaN), "timeout" (the wall-clock budget was exceeded, or an isolated episode
/// passed its hard limit and was killed), "crash" (an isolated episode's worker process died:
/// figures.error names the signal; engine/isolation.h).
enum class EpisodeStatus { kOk, kSolverFailure, kTimeout, kCrash };

/// The stored name of a status ("ok", "solver_failure", "timeout", "crash").
const char* StatusName(EpisodeStatus s);
/// The status of a stored name; nullopt for a name that is none of them.
std::optional<EpisodeStatus> ParseStatus(const std::string& name);

/// One applied push (params.pushes[]): what the episode applied and the gait event it met.
struct PushRecord {
  std::size_t fault{0};            ///< the campaign's fault that pushed
  double t_s{0.0};                 ///< start time
  double duration_s{0.0};
  std::array<double, 3> force_N{0.0, 0.0, 0.0};  ///< world frame (the peak of a shaped profile)
  double impulse_Ns{0.0};
  std::string support;             ///< the controller's stance side at the start ("right"/"left")
  double phase{0.0};               ///< time since the controller's exchange / nominal step time
  std::int64_t step{0};            ///< the controller's step count at the start
  /// While the plant's own exchange lags the controller's (a multibody plant's contact): the
  /// plant's support side and step count at the start.
  std::optional<std::string> plant_support;
  std::optional<std::int64_t> plant_step;
  std::optional<std::string> profile;  ///< the pulse shape when not "rect" (e.g. "half_sine")
  std::optional<double> envelope_k;    ///< an envelope-relative push's multiple k of the boundary
};

/// What one fault of the campaign did in the episode (params.faults[]): whether it was drawn to
/// act, when its window opened and when it first moved its signal, and by how much.
struct FaultRecord {
  std::size_t fault{0};
  std::string channel;
  std::string type;
  bool present{false};
  std::optional<std::vector<double>> value;  ///< a channel fault's parameters (pushes: none)
  std::optional<double> t_open_s;
  std::optional<double> t_active_s;
  /// Pushes: the largest force applied [N]; channels: max |faulted − clean|. Non-finite values
  /// are stored as null with "non_finite": true.
  double max_abs_effect{0.0};
};

/// A sweep row's place in its grid (params.sweep, engine/sweep.h).
struct SweepRecord {
  std::int64_t point{0};
  std::int64_t episode{0};
  std::map<std::string, double> values;  ///< axis name → the point's value
};

/// The drawn parameters of an episode (deterministic).
struct EpisodeParams {
  /// false for a row whose episode recorded nothing (a timeout or a crash: params are {}
  /// there, or only the sweep's place); the pushes key is written when true or when there are
  /// pushes.
  bool drawn{false};
  std::vector<PushRecord> pushes;
  /// One per fault of the campaign, in campaign order; absent (empty) for a campaign without
  /// faults.
  std::vector<FaultRecord> faults;
  std::optional<SweepRecord> sweep;
};

/// What the episode measured. A timed-out or crashed episode measured nothing (`measured`
/// false: the record keeps only its error).
struct EpisodeFigures {
  bool measured{false};
  std::optional<double> mean_step_time_s;  ///< absent with fewer than two support exchanges
  std::array<double, 2> com_displacement_W_m{0.0, 0.0};
  double mean_speed_mps{0.0};
  double heading_change_rad{0.0};
  std::int64_t integrator_steps{0};
  std::int64_t rhs_evaluations{0};
  std::optional<std::string> error;        ///< why the episode stopped when it was not "ok"
};

/// Where an episode came from: {"kind": "sampled", "index": i} for a campaign's sampled
/// episode, or what chose it (a search's record: kind plus the chooser's own fields).
struct EpisodeOrigin {
  std::string kind{"sampled"};
  std::optional<std::int64_t> index;       ///< a sampled episode's index
  /// The chooser's fields besides kind (e.g. an envelope's direction and phase), as it gave
  /// them: each analysis (src/analysis) owns the shape of its own.
  nlohmann::json fields = nlohmann::json::object();

  static EpisodeOrigin Sampled(std::int64_t i) { return {"sampled", i, nlohmann::json::object()}; }
  bool IsSampled() const { return kind == "sampled"; }
  bool operator==(const EpisodeOrigin& o) const { return kind == o.kind && index == o.index && fields == o.fields; }
  bool operator!=(const EpisodeOrigin& o) const { return !(*this == o); }
};

struct EpisodeResult {
  std::int64_t index{0};
  std::uint64_t seed{0};             ///< the campaign seed (episode i is keyed by (seed, i))
  EpisodeParams params;
  bool fell{false};
  std::optional<double> t_fall_s;
  std::string fall_reason;
  EpisodeStatus status{EpisodeStatus::kOk};
  std::int64_t steps{0};             ///< support exchanges during the episode
  double sim_time_s{0.0};            ///< simulated time reached
  bool terminated_early{false};      ///< stopped at a fall before the campaign duration
  EpisodeFigures figures;
  std::vector<Verdict> verdicts;     ///< one per requirement, in requirement-set order
  double wall_time_s{0.0};           ///< not deterministic: never exported
  /// Where the episode came from and the scenario it ran, stored beside the row so that the
  /// row replays; absent (null) in databases written before they were kept. Exported only for
  /// episodes that were not sampled (a sampled campaign's export stays as it always was). The
  /// scenario's type (engine/scenario.h Scenario) lives above the store, so the record keeps it
  /// as its JSON (ScenarioToJson / ScenarioFromJson convert).
  std::optional<EpisodeOrigin> origin;
  nlohmann::json scenario;
};

/// Deterministic JSON of a result (the `export` line): no wall time, host or path.
/// Infinite margins are written as null. (store/record_codec.cc)
nlohmann::json ResultToJson(const EpisodeResult& r);

/// Every field of a result, wall time, origin and scenario included, with non-finite doubles
/// as strings ("inf", "-inf", "nan"), so that ResultFromWire gives back the same result bit for
/// bit (what the ranks of an MPI search and an isolated worker send). (store/record_codec.cc)
nlohmann::json ResultToWire(const EpisodeResult& r);
EpisodeResult ResultFromWire(const nlohmann::json& j);

}  // namespace gaitproof
