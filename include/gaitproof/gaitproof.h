#pragma once
/// gaitproof's programmatic entry point: load a campaign, run chosen scenarios through the one
/// episode loop, read their verdicts, and (optionally) keep every episode in a results
/// database from which each replays (`gaitproof replay DB --episode I`).
///
///   namespace gp = gaitproof::api;
///   gp::Session s = gp::Session::Load("campaigns/paper_lipm.yaml");
///   gp::Scenario sc = s.EmptyScenario();          // every fault present, no push yet
///   sc.faults[0].pushes.push_back(gp::PushOccurrence::AtPhase(0.5, {0.0, 8.0, 0.0}, 0.05));
///   std::vector<gp::EpisodeOutcome> r = s.Run({sc});
///   bool fell = r[0].fell;  const gp::Verdict* v = r[0].Find("FALL-01");
///
/// Scenarios (docs/scenarios.md) hold every value an episode would draw; `Box()` gives the
/// support of the campaign's distributions, the ranges a scenario's values must lie in. A
/// scenario outside them is refused (InputError naming the field) before any episode runs.
///
/// Every type here belongs to this header: the engine behind it is not part of the API. A
/// campaign with sweep axes is refused (InputError): a session runs one campaign.
///
/// Threading: a Session owns a pool of worker threads (one plant each); call it from one
/// thread at a time. Results are a pure function of the scenarios: the same for any thread
/// count.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gaitproof::api {

/// Bad input (a campaign file, a scenario, an option): nothing ran. The message names the file
/// or the field.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// A failure while running (an I/O error, a broken invariant).
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A vector in the world frame {W} (x forward at the start, y left, z up), SI units.
struct Vec3 {
  double x{0.0};
  double y{0.0};
  double z{0.0};
};

/// The force profile of a push over its duration.
enum class PushProfile {
  kRectangular,  ///< constant at the peak force
  kHalfSine,     ///< a half sine wave peaking at the peak force
};

/// When a push occurrence starts (docs/scenarios.md).
enum class PushTiming {
  kAtTrigger,    ///< at the firing of the fault's trigger, as a sampled episode would
  kAtPhase,      ///< at phase·T_nominal after the support exchange that began the step in which the trigger fired
  kAtTime,       ///< at t_s, independent of the trigger
  kAtStepPhase,  ///< at phase·T_nominal after the exchange that begins step `step`, independent of the trigger
};

/// One push of a push fault: occurrence k of a fault is its trigger's k-th firing (a timing
/// independent of the trigger consumes no firing). Build one with a named constructor.
struct PushOccurrence {
  Vec3 force_N;                                    ///< peak force through the COM, {W} [N]
  double duration_s{0.0};                          ///< pulse length [s], > 0
  PushProfile profile{PushProfile::kRectangular};
  PushTiming timing{PushTiming::kAtTrigger};
  double phase{0.0};                               ///< kAtPhase, kAtStepPhase: in [0, 1)
  double t_s{0.0};                                 ///< kAtTime [s]
  std::int64_t step{0};                            ///< kAtStepPhase: the step count

  static PushOccurrence AtTrigger(Vec3 force_N, double duration_s, PushProfile profile = PushProfile::kRectangular);
  static PushOccurrence AtPhase(double phase, Vec3 force_N, double duration_s,
                                PushProfile profile = PushProfile::kRectangular);
  static PushOccurrence AtTime(double t_s, Vec3 force_N, double duration_s,
                               PushProfile profile = PushProfile::kRectangular);
  static PushOccurrence AtStepPhase(std::int64_t step, double phase, Vec3 force_N, double duration_s,
                                    PushProfile profile = PushProfile::kRectangular);
};

/// What one fault of the campaign draws in an episode.
struct FaultDraw {
  bool present{true};
  /// A channel fault's parameters (bias offsets, scale factors, noise std, {delay_s},
  /// {period_s, duty}; empty for off, stuck and non-finite faults).
  std::vector<double> value;
  /// A push fault's occurrences, in firing order.
  std::vector<PushOccurrence> pushes;
};

/// Everything an episode draws: one FaultDraw per fault of the campaign, in order, and the key
/// of its process noise (sensor noise, per-episode biases).
struct Scenario {
  std::uint64_t noise_seed{0};
  std::uint64_t noise_index{0};
  std::vector<FaultDraw> faults;
};

/// The campaign's distribution over one value.
enum class Distribution { kFixed, kUniform, kNormal, kChoice };

/// One value a scenario sets, and the support of the campaign's distribution for it: [lo, hi]
/// (lo == hi for a fixed value, an infinite bound for an untruncated one), or `choices`.
struct Range {
  std::string key;   ///< e.g. "faults[0].pushes[k].force_N.x", "faults[1].value[0]"
  std::string unit;  ///< "N", "s", "Ns", "deg", "1" or the channel's unit
  double lo{0.0};
  double hi{0.0};
  std::vector<double> choices;
  Distribution distribution{Distribution::kFixed};
};

/// How a push fault's ranges are given.
enum class PushForm {
  kNotAPush,   ///< a channel fault: the ranges are its values
  kCartesian,  ///< force_N.x, force_N.y, force_N.z, then the duration
  kPolar,      ///< magnitude_N or impulse_Ns, direction_deg, then the duration
};

/// The search box of one fault of the campaign.
struct FaultBox {
  std::size_t fault{0};
  std::string channel;  ///< e.g. "push.com", "imu.gyro"
  bool optional{false}; ///< 0 < probability < 1: whether it is present is a free choice
  bool push{false};
  PushForm push_form{PushForm::kNotAPush};
  std::vector<Range> ranges;  ///< a push: those of each occurrence
};

enum class EpisodeStatus {
  kOk,
  kSolverFailure,  ///< the plant threw, refused an input or produced a NaN
  kTimeout,        ///< the campaign's episode_timeout_s was exceeded
  kCrash,          ///< an isolated worker process died
};

/// One requirement's verdict on an episode (docs/monitors.md).
struct Verdict {
  std::string requirement_id;  ///< e.g. "FALL-01"
  bool passed{true};
  double worst_margin{0.0};    ///< in `unit`; below 0 when violated; infinite when never sampled
  std::string unit;
  double t_worst_s{0.0};
  std::optional<double> first_violation_s;
  double violation_duration_s{0.0};
  std::string reason;          ///< for latched verdicts (a fall, a solver failure)
  std::string monitor;         ///< e.g. "zmp_in_support_polygon", "stl"
  double undefined_duration_s{0.0};  ///< time with no defined margin [s]
  double char_scale{1.0};            ///< the margin's characteristic scale
  std::int64_t n_samples{0};
};

/// One push an episode applied (the export's params.pushes[]).
struct AppliedPush {
  std::size_t fault{0};        ///< the campaign's fault that pushed
  double t_s{0.0};             ///< start time [s]
  double duration_s{0.0};
  Vec3 force_N;                ///< peak force, {W} [N]
  double impulse_Ns{0.0};
  std::string support;         ///< the controller's stance side at the start ("right"/"left")
  double phase{0.0};           ///< time since the controller's exchange / nominal step time
  std::int64_t step{0};        ///< the controller's step count at the start
  std::optional<std::string> plant_support;  ///< the plant's, while its exchange lags
  std::optional<std::int64_t> plant_step;
  std::optional<std::string> profile;        ///< the pulse shape when not rectangular
};

/// What one fault of the campaign did in an episode (the export's params.faults[]).
struct FaultEffect {
  std::size_t fault{0};
  std::string channel;
  std::string type;
  bool present{false};
  std::optional<std::vector<double>> value;  ///< a channel fault's parameters
  std::optional<double> t_open_s;
  std::optional<double> t_active_s;
  double max_abs_effect{0.0};  ///< pushes: the largest force [N]; channels: max |faulted - clean|
};

/// A sweep row's place in its grid (the export's params.sweep).
struct SweepPlace {
  std::int64_t point{0};
  std::int64_t episode{0};
  std::vector<std::pair<std::string, double>> values;  ///< axis name and value, by name
};

/// What an episode measured (the export's figures); nothing when `measured` is false (a
/// timed-out or crashed episode).
struct EpisodeFigures {
  bool measured{false};
  std::optional<double> mean_step_time_s;
  double com_displacement_x_W_m{0.0};
  double com_displacement_y_W_m{0.0};
  double mean_speed_mps{0.0};
  double heading_change_rad{0.0};
  std::int64_t integrator_steps{0};
  std::int64_t rhs_evaluations{0};
  std::optional<std::string> error;  ///< why the episode stopped when its status is not ok
};

/// Where a stored episode came from: "sampled" with its index, or what chose it.
struct EpisodeOrigin {
  std::string kind;
  std::optional<std::int64_t> index;
  std::string fields_json{"{}"};  ///< the chooser's own fields besides kind, a JSON object
};

/// What one episode did: every field of its `gaitproof export` line.
struct EpisodeOutcome {
  std::int64_t index{0};  ///< its row in the session's database (or its sampled index)
  std::uint64_t seed{0};  ///< the campaign's seed
  bool fell{false};
  std::optional<double> t_fall_s;
  std::string fall_reason;
  EpisodeStatus status{EpisodeStatus::kOk};
  std::int64_t steps{0};  ///< support exchanges
  double sim_time_s{0.0};
  bool terminated_early{false};   ///< stopped at a fall before the campaign's duration
  std::vector<Verdict> verdicts;  ///< one per requirement, in the requirement set's order
  /// Whether the episode recorded its draws (false for a timed-out or crashed row).
  bool drawn{false};
  std::vector<AppliedPush> pushes;  ///< in the order applied
  std::vector<FaultEffect> faults;  ///< one per fault of the campaign (none without faults)
  std::optional<SweepPlace> sweep;
  EpisodeFigures figures;
  /// A chosen episode's origin and scenario (exported for episodes that were not sampled).
  std::optional<EpisodeOrigin> origin;
  std::optional<Scenario> scenario;
  /// The verdict for requirement `id`, or null.
  const Verdict* Find(const std::string& id) const;
};

struct SessionOptions {
  int threads{0};  ///< worker threads; 0: all cores
  /// When non-empty, every episode run is written to this results database of chosen episodes
  /// (created; it must not exist unless `resume`). Rows are numbered 0, 1, ... in run order.
  std::string db_path;
  /// The database's label (its run_info kind, e.g. "example:push_probe"), recorded as every
  /// episode's origin; not "sampled".
  std::string label{"explicit"};
  /// With db_path naming an existing database of this campaign and label: continue it. Its
  /// rows are served to the first runs (each must be the episode asked for) and only the
  /// episodes past them run.
  bool resume{false};
};

class Session {
 public:
  /// Loads and validates a campaign file (InputError naming the file and the key).
  static Session Load(const std::string& campaign_file, const SessionOptions& options = {});
  ~Session();
  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;

  /// The campaign's name.
  std::string CampaignName() const;
  /// The search box: per fault of the campaign, the support of each of its distributions.
  std::vector<FaultBox> Box() const;
  /// A scenario with every fault of probability > 0 present, channel faults at the midpoint of
  /// their box (for a choice, its first value), and no push occurrence: a template to fill.
  Scenario EmptyScenario() const;
  /// Refuses (InputError naming the field) a scenario the campaign cannot run.
  void Validate(const Scenario& scenario) const;
  /// Validates every scenario first (none runs if one is invalid), then runs them; outcomes in
  /// the order given.
  std::vector<EpisodeOutcome> Run(const std::vector<Scenario>& scenarios);
  /// Runs sampled episodes of the campaign by index (as `gaitproof run` would); not stored.
  std::vector<EpisodeOutcome> RunSampled(const std::vector<std::int64_t>& indices);
  /// Runs sampled episodes and writes them to `db_path`, a results database of the campaign's
  /// sampled run (what `gaitproof run` writes, with only these indices): created when absent;
  /// an existing one must hold this campaign (config hash) and none of these indices
  /// (InputError naming the file). Marked complete once every index is stored.
  std::vector<EpisodeOutcome> RunSampled(const std::vector<std::int64_t>& indices, const std::string& db_path);
  /// Episodes served from a resumed database's rows so far.
  std::int64_t ResumedEpisodes() const;

 private:
  struct Impl;
  explicit Session(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A results database's manifest: the campaign it ran and the build that ran it.
struct Manifest {
  std::string campaign_name;
  std::string config_hash;
  std::string code_version;
  std::string created_utc;
  std::int64_t episodes{0};     ///< the campaign's episode count (every sweep point's)
  std::uint64_t seed{0};
  std::string kind;             ///< "sampled" or what chose the episodes (e.g. "explicit")
  bool complete{false};         ///< every episode of a sampled run is stored
  std::int64_t stored{0};       ///< rows stored
  std::string campaign_json;    ///< the fully resolved campaign, a JSON object
  std::string provenance_json;  ///< the build's provenance, a JSON object
};

/// Reads a results database's manifest (InputError naming the file when it is not one).
Manifest ReadManifest(const std::string& db_path);
/// Reads every episode of a results database, by index, as `gaitproof export` lists them.
std::vector<EpisodeOutcome> ReadEpisodes(const std::string& db_path);

/// A per-tick trace (the columns of `gaitproof replay --trace`, docs/commands.md), by column.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  ///< values[c][k]: column c at tick k
};

/// Reads a trace CSV (as `gaitproof replay --trace` writes it; InputError naming the file).
Trace ReadTrace(const std::string& csv_path);

/// One episode of a results database run again, with its trace.
struct Replay {
  EpisodeOutcome stored;
  EpisodeOutcome replayed;
  bool reproduces{false};  ///< the replayed episode's export line is the stored one's
  Trace trace;
};

/// Re-runs episode `episode` of the campaign stored in `db_path` (a sampled episode from its
/// index, a chosen one from its stored scenario), as `gaitproof replay` does.
Replay ReplayEpisode(const std::string& db_path, std::int64_t episode);

/// A formula's robustness over a trace (as `gaitproof stl check`).
struct StlResult {
  std::string formula;
  std::string unit;
  std::string time_column;       ///< "time_s" or "t"
  double period_s{0.0};
  std::size_t samples{0};
  /// The verdict as a monitor keeps it: over the body of an outermost `always`, else at t0.
  bool over_always_body{false};
  double robustness{0.0};        ///< the worst margin (an `always`), else the robustness at t0
  bool passed{false};
  std::optional<double> t_worst_s;
  std::optional<double> first_violation_s;
  double violation_duration_s{0.0};
  double undefined_duration_s{0.0};
  /// The robustness at every sample of the verdict's formula (the body of an outermost
  /// `always`, else the whole formula).
  std::vector<double> series;
};

/// The robustness of `formula` (docs/requirements.md) over `trace`, whose columns are its
/// signals and which has a time column "time_s" or "t" sampled at a fixed period. InputError
/// naming `origin` for a bad formula or trace.
StlResult StlCheck(const Trace& trace, const std::string& formula, const std::string& origin = "trace");

}  // namespace gaitproof::api
