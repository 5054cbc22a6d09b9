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
  double worst_margin{0.0};    ///< in `unit`; below 0 when violated
  std::string unit;
  double t_worst_s{0.0};
  std::optional<double> first_violation_s;
  double violation_duration_s{0.0};
  std::string reason;          ///< for latched verdicts (a fall, a solver failure)
};

/// What one episode did.
struct EpisodeOutcome {
  std::int64_t index{0};  ///< its row in the session's database (or its sampled index)
  bool fell{false};
  std::optional<double> t_fall_s;
  std::string fall_reason;
  EpisodeStatus status{EpisodeStatus::kOk};
  std::int64_t steps{0};  ///< support exchanges
  double sim_time_s{0.0};
  std::vector<Verdict> verdicts;  ///< one per requirement, in the requirement set's order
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
  /// Episodes served from a resumed database's rows so far.
  std::int64_t ResumedEpisodes() const;

 private:
  struct Impl;
  explicit Session(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gaitproof::api
