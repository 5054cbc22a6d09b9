#pragma once
/// Campaign files (campaigns/*.yaml): plant, robot spec, controller, gait command schedule,
/// fault distributions, requirement set, episode count and seed. Loaded strictly and validated
/// once; its fully resolved form (robot spec and requirement set inlined, defaults included)
/// is what the results manifest stores and hashes, and what `replay` runs again.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "control/controller.h"
#include "core/config.h"
#include "core/random.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "engine/plants.h"
#include "engine/push_envelope.h"

namespace gaitproof {

/// A visitor of a std::variant made of one lambda per alternative.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// A scalar distribution written in a campaign file:
///   3.0                                   fixed value
///   {fixed: 3.0}
///   {uniform: [lo, hi]}
///   {normal: {mean: m, std: s, min: a, max: b}}   (truncated to [a, b] by resampling)
///   {choice: [v1, v2, ...]}
/// held as one of the laws of namespace dist.
/// The laws a Distribution can have.
namespace dist {
struct Fixed {
  double value{0.0};
};
struct Uniform {
  double lo{0.0}, hi{0.0};
};
/// Truncated to [min, max] by resampling (an infinite bound: untruncated on that side).
struct Normal {
  double mean{0.0}, std{0.0};
  double min{-std::numeric_limits<double>::infinity()};
  double max{std::numeric_limits<double>::infinity()};
};
struct Choice {
  std::vector<double> values;  ///< non-empty
};
using Law = std::variant<Fixed, Uniform, Normal, Choice>;
}  // namespace dist

struct Distribution {
  dist::Law law;

  static Distribution Fixed(double v) { return Distribution{dist::Fixed{v}}; }
  static Distribution Uniform(double lo, double hi) { return Distribution{dist::Uniform{lo, hi}}; }
  template <class L>
  bool Is() const { return std::holds_alternative<L>(law); }
  /// The law's name as written: "fixed", "uniform", "normal" or "choice".
  const char* KindName() const;

  double Sample(RandomStream& rng) const;
  /// The smallest and largest values the distribution can produce.
  double Min() const;
  double Max() const;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

struct Vec3Distribution {
  Distribution x, y, z;
  template <class A>
  void Visit(A& a) {
    a.Field("x", x);
    a.Field("y", y);
    a.Field("z", z);
  }
};

/// A vector of distributions, one per component of a channel:
///   0.01 | {uniform: [a, b]} | ...          one draw, used for every component
///   [0.01, {normal: {...}}, 0, 0]          one distribution per component (length = channel's)
struct VectorDistribution {
  std::vector<Distribution> components;
  bool broadcast{true};

  static VectorDistribution Fixed(double v) {
    VectorDistribution d;
    d.components = {Distribution::Fixed(v)};
    return d;
  }
  /// `n` values (n = the channel's dimension; ignored for a per-component list).
  std::vector<double> Sample(RandomStream& rng, std::size_t n) const;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

/// Writes `key` only when `value` differs from `def` (loading always reads it). Fields added
/// after the first campaign format use it, so campaigns that do not use them keep their
/// resolved JSON and config hash.
template <class A, class T>
void FieldUnlessDefault(A& a, const char* key, T& value, const T& def, const Range& range = Range::Any()) {
  if constexpr (A::kLoading) {
    a.Field(key, value, range);
  } else {
    if (ToJson(value) != ToJson(def)) a.Field(key, value, range);
  }
}

/// A written choice held as an enum: `names[e]` is the text of value e (loading refuses any
/// other text with the archive's own message; writing gives the text back).
template <class A, class E, std::size_t N>
void EnumChoice(A& a, const char* key, E& value, const std::array<const char*, N>& names) {
  std::string text = names[static_cast<std::size_t>(value)];
  if constexpr (A::kLoading) {
    a.Choice(key, text, std::vector<std::string>(names.begin(), names.end()));
    for (std::size_t i = 0; i < N; ++i)
      if (text == names[i]) value = static_cast<E>(i);
  } else {
    a.Choice(key, text, {});
  }
}

/// The gait-state part of a trigger: step, support and phase (see TriggerSpec).
struct GaitCondition {
  enum class Support { kAny, kSingle, kDouble, kLeft, kRight };
  static constexpr std::array<const char*, 5> kSupportNames = {"any", "single", "double", "left", "right"};

  std::optional<std::int64_t> step;
  Support support{Support::kAny};
  std::vector<double> phase;  ///< empty: any phase; else [lo, hi)

  /// Whether it constrains anything.
  bool Any() const { return step.has_value() || support != Support::kAny || !phase.empty(); }
  /// Whether the gait state `tr` meets it (phase: time since the exchange / nominal step time).
  bool Holds(const Truth& tr, double nominal_step_s) const {
    if (step && tr.step_count != *step) return false;
    switch (support) {
      case Support::kAny: break;
      case Support::kSingle: if (tr.feet[0].in_contact && tr.feet[1].in_contact) return false; break;
      case Support::kDouble: if (!(tr.feet[0].in_contact && tr.feet[1].in_contact)) return false; break;
      case Support::kLeft: if (tr.support != Side::kLeft) return false; break;
      case Support::kRight: if (tr.support != Side::kRight) return false; break;
    }
    if (!phase.empty()) {
      const double p = tr.t_since_exchange_s / nominal_step_s;
      if (p < phase[0] || p >= phase[1]) return false;
    }
    return true;
  }
};

/// When a fault acts.
///
/// Pushes (push.* channels) are events. Exactly one of:
///   at_s: once, at that time;
///   every: gait_cycle — at the start of each gait cycle of two steps (the controller's
///          exchanges onto the right foot: its step count and its support side, the same gait
///          event on every plant), from from_s on;
///          step — at every support exchange from from_s on;
///          period — every period_s seconds from from_s on;
///   gait state (step / support / phase): once each time the gait state enters the condition
///          (e.g. {step: 3, phase: [0.25, 1]} pushes once, a quarter into step 3).
/// Every other channel is a gate: the fault acts while t ∈ [from_s, until_s) (at_s is a
/// synonym of from_s for them) and the gait state meets step / support / phase.
///   step: K — during step K only (K support exchanges since the start);
///   support: any | single | double | left | right — support state (truth: both feet in
///          contact is double support; the LIPM's exchange is instantaneous, so it never is);
///   phase: [lo, hi] — time since the last exchange over the nominal step time, in [lo, hi).
///
/// The written keys are kept as written (the resolved campaign holds every one of them, and a
/// combination ValidateFaults refuses must still load to be refused there, with its message);
/// a push's trigger is then one of the typed forms of Push(), decided once per episode.
struct TriggerSpec {
  enum class Every { kNone, kGaitCycle, kStep, kPeriod };
  static constexpr std::array<const char*, 4> kEveryNames = {"none", "gait_cycle", "step", "period"};

  /// The forms of a push's trigger.
  struct Once { double at_s; };        ///< at_s
  struct EveryStep {};                 ///< every: step
  struct EveryGaitCycle {};            ///< every: gait_cycle
  struct EveryPeriod { double period_s; };  ///< every: period
  struct OnGaitState {};               ///< entering the gait condition
  using PushForm = std::variant<Once, EveryStep, EveryGaitCycle, EveryPeriod, OnGaitState>;

  std::optional<double> at_s;
  Every every{Every::kNone};
  double period_s{0.0};
  double from_s{0.0};
  double until_s{std::numeric_limits<double>::infinity()};
  GaitCondition gait;

  bool HasGaitCondition() const { return gait.Any(); }
  /// The form of a push's trigger (one that passed ValidateFaults: exactly one form given).
  PushForm Form() const {
    if (gait.Any()) return OnGaitState{};
    switch (every) {
      case Every::kStep: return EveryStep{};
      case Every::kGaitCycle: return EveryGaitCycle{};
      case Every::kPeriod: return EveryPeriod{period_s};
      case Every::kNone: break;
    }
    return Once{at_s ? *at_s : from_s};
  }
  /// Start of a channel fault's window (at_s is a synonym of from_s there) and of a timed
  /// push trigger's first firing.
  double Start() const { return at_s ? *at_s : from_s; }

  template <class A>
  void Visit(A& a) {
    a.Field("at_s", at_s, Range::NonNegative());
    EnumChoice(a, "every", every, kEveryNames);
    a.Field("period_s", period_s, Range::NonNegative());
    a.Field("from_s", from_s, Range::NonNegative());
    // JSON has no infinity: an open end is absent or null.
    std::optional<double> u;
    if (std::isfinite(until_s)) u = until_s;
    a.Field("until_s", u, Range::NonNegative());
    if constexpr (A::kLoading) until_s = u ? *u : std::numeric_limits<double>::infinity();
    FieldUnlessDefault(a, "step", gait.step, std::optional<std::int64_t>{}, Range::NonNegative());
    if (A::kLoading || gait.support != GaitCondition::Support::kAny)
      EnumChoice(a, "support", gait.support, GaitCondition::kSupportNames);
    FieldUnlessDefault(a, "phase", gait.phase, std::vector<double>{}, Range::Closed(0.0, 10.0));
  }
};

/// `impulse_envelope:` a push's impulse relative to a measured push-recovery envelope
/// (docs/search.md §"Envelope-relative pushes"):
///   {file: PATH, k: DIST, phase: DIST}
/// PATH: an envelope.json written by `gaitproof envelope` (relative to the campaign file), read
/// and checked at load; its cells' boundaries are what the resolved campaign holds (key `grid`,
/// in place of `file`), so a changed envelope is a changed protocol and a replay needs no file.
/// Per occurrence the push draws its direction (the push's direction_deg), then its phase
/// (default: uniform over [0, the grid's last phase]) and k; its impulse is k times the
/// envelope's boundary interpolated at (direction, phase) (EnvelopeGrid::Boundary), and it
/// starts at that phase of the step its trigger fired in (the trigger must fire at exchanges,
/// every: step or gait_cycle, as the envelope's own push does).
struct EnvelopeImpulse {
  EnvelopeGrid grid;
  Distribution k;
  std::optional<Distribution> phase;
  /// The phase's distribution (the default when none was given).
  Distribution Phase() const {
    return phase ? *phase : Distribution::Uniform(0.0, grid.LastPhase());
  }
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

/// The parameters of each fault type (see FaultSpec).
namespace fault {
struct Push {
  Vec3Distribution force_N;  ///< force through the COM / on the torso [N]
  /// Pulse length [s] (key `pulse_s`; `duration_s` is the episode's length, at the top level
  /// of the campaign).
  Distribution pulse_s{Distribution::Fixed(0.05)};
  std::optional<Distribution> magnitude_N;
  std::optional<Distribution> impulse_Ns;
  std::optional<Distribution> direction_deg;
  std::optional<Distribution> elevation_deg;
  std::optional<EnvelopeImpulse> impulse_envelope;
  std::string profile{"rect"};
  /// Whether the drawn magnitude is an impulse (impulse_Ns or impulse_envelope) rather than a force.
  bool ByImpulse() const { return impulse_Ns.has_value() || impulse_envelope.has_value(); }
  /// Whether the push is given in polar form (magnitude_N, impulse_Ns or impulse_envelope).
  bool Polar() const { return magnitude_N.has_value() || ByImpulse(); }
};
struct Off {
  bool dropout{false};  ///< written as its synonym `dropout`
};
struct Stuck {};
struct Bias {
  VectorDistribution offset;
};
struct Scale {
  VectorDistribution factor;
};
struct Noise {
  VectorDistribution std;  ///< key "std"
};
struct Delay {
  Distribution delay_s;
};
struct Intermittent {
  Distribution period_s;
  Distribution duty;
};
struct NonFinite {};
using Params = std::variant<Push, Off, Stuck, Bias, Scale, Noise, Delay, Intermittent, NonFinite>;

/// A fault as a campaign file writes it: every parameter key of every type, as given (the keys
/// a type does not take are refused by ValidateFaults, after the channel is checked).
struct Written {
  std::string channel;
  std::string type{"push"};
  TriggerSpec trigger;
  Push push;
  std::optional<VectorDistribution> offset;
  std::optional<VectorDistribution> factor;
  std::optional<VectorDistribution> noise_std;  ///< key "std"
  std::optional<Distribution> delay_s;
  std::optional<Distribution> period_s;
  std::optional<Distribution> duty;
  double probability{1.0};

  template <class A>
  void Visit(A& a) {
    a.Required("channel", channel);
    if constexpr (A::kLoading) {
      a.Choice("type", type, {"push", "off", "dropout", "stuck", "bias", "scale", "noise", "delay",
                              "intermittent", "non_finite"});
    } else if (type != "push") {
      a.Choice("type", type, {});
    }
    a.Required("trigger", trigger);
    a.Field("force_N", push.force_N);
    if constexpr (A::kLoading) {
      if (a.node().node()["duration_s"])
        a.node().Child("duration_s").Fail("a push's length is 'pulse_s' (renamed); 'duration_s' is the episode's length, at the top level of the campaign");
    }
    a.Field("pulse_s", push.pulse_s);
    FieldUnlessDefault(a, "magnitude_N", push.magnitude_N, std::optional<Distribution>{});
    FieldUnlessDefault(a, "impulse_Ns", push.impulse_Ns, std::optional<Distribution>{});
    FieldUnlessDefault(a, "direction_deg", push.direction_deg, std::optional<Distribution>{});
    FieldUnlessDefault(a, "elevation_deg", push.elevation_deg, std::optional<Distribution>{});
    FieldUnlessDefault(a, "impulse_envelope", push.impulse_envelope, std::optional<EnvelopeImpulse>{});
    if constexpr (A::kLoading) {
      a.Choice("profile", push.profile, {"rect", "half_sine"});
    } else if (push.profile != "rect") {
      a.Choice("profile", push.profile, {});
    }
    FieldUnlessDefault(a, "offset", offset, std::optional<VectorDistribution>{});
    FieldUnlessDefault(a, "factor", factor, std::optional<VectorDistribution>{});
    FieldUnlessDefault(a, "std", noise_std, std::optional<VectorDistribution>{});
    FieldUnlessDefault(a, "delay_s", delay_s, std::optional<Distribution>{});
    FieldUnlessDefault(a, "period_s", period_s, std::optional<Distribution>{});
    FieldUnlessDefault(a, "duty", duty, std::optional<Distribution>{});
    FieldUnlessDefault(a, "probability", probability, 1.0, Range::Closed(0.0, 1.0));
  }
};
}  // namespace fault

/// One fault of the campaign, addressed to a channel the plant or the engine declares.
///
/// `type` and its parameters (each a distribution, drawn once per episode from the stream
/// (seed, episode, "fault/<i>/params")), held as the alternative of fault::Params of the type:
///   push (push.*)       force_N {x, y, z} [N], or magnitude_N (or impulse_Ns) with
///                       direction_deg (azimuth in {W}, 0 = +x, 90 = +y) and elevation_deg;
///                       pulse_s [s]; profile rect (constant force) or half_sine (peak
///                       magnitude, impulse = peak·duration·2/π, applied as 8 constant pieces)
///   off (= dropout)     the signal reads zero
///   stuck               the signal holds its last value before the fault
///   bias                signal + offset            (offset: per component, channel units)
///   scale               signal · factor            (factor: per component)
///   noise               signal + N(0, std²) per sample, own stream (std: per component)
///   delay               the signal as it was delay_s [s] earlier
///   intermittent        lost (the consumer keeps the last delivered sample) for the first
///                       duty·period_s of every period_s from activation
///   non_finite          the signal reads NaN (a plant must turn it into solver_failure)
/// `probability`: the fault is present in an episode with this probability (drawn from
/// (seed, episode, "fault/<i>/present")); absent episodes record present: false.
///
/// A file's fault is read as fault::Written (every key of every type) and turned into its
/// type's parameters; the keys the type does not take, and those it needs that were not
/// given, are kept for ValidateFaults to refuse with the channel checked first. The resolved
/// form is written back through fault::Written, as it always was.
struct FaultSpec {
  std::string channel;  ///< e.g. "push.com", "feedback.com", "command.zmp"
  TriggerSpec trigger;
  fault::Params params;
  double probability{1.0};
  /// Parameter keys given that the type does not take, and keys it needs that were not given,
  /// in the order ValidateFaults reports them (both empty in a valid campaign).
  std::vector<std::string> stray_keys, missing_keys;

  bool IsPush() const { return std::holds_alternative<fault::Push>(params); }
  /// A push's parameters (an internal error for a fault that is not a push).
  const fault::Push& push() const;
  fault::Push& push();
  /// The type as written: "push", "off", "dropout", "stuck", ...
  const char* TypeName() const;

  fault::Written ToWritten() const;
  void FromWritten(const fault::Written& w);

  template <class A>
  void Visit(A& a) {
    fault::Written w = ToWritten();
    w.Visit(a);
    if constexpr (A::kLoading) FromWritten(w);
  }
};

/// The velocity command until `until_s` (segments in increasing time order).
struct GaitSegment {
  double until_s{0.0};
  double vx_mps{0.0};
  double vy_mps{0.0};
  double vyaw_radps{0.0};

  template <class A>
  void Visit(A& a) {
    a.Required("until_s", until_s, Range::Positive());
    a.Field("vx_mps", vx_mps);
    a.Field("vy_mps", vy_mps);
    a.Field("vyaw_radps", vyaw_radps);
  }
};

/// `robot:` a path to a robot spec file (relative to the campaign file), the spec inline, or a
/// file with changes: `{file: PATH, override: {limits: {zmp_y_m: [-0.015, 0.015]}}}`, the
/// override merged into the file's spec key by key (maps merge, any other value replaces; a key
/// the spec does not have is refused as in the file). The resolved campaign holds the spec that
/// results, so a campaign that pins a value with an override resolves (and hashes) exactly as
/// one naming a file with that value. Its plant sections are loaded and validated by the plants
/// that own them (ResolveRobotSpec).
struct RobotRef {
  RobotSpec spec;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

/// `requirements:` a path to a requirement set file or the set inline.
struct RequirementsRef {
  RequirementSet set;
  std::string origin;  ///< where the set was read (file, or campaign and key), for messages; not stored
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const { return gaitproof::ToJson(set); }
};

/// The most control ticks (duration_s / controller.period_s) an episode may have; a campaign
/// beyond it is refused at load (see ValidateCampaign in campaign.cc for why 1e7).
constexpr double kMaxEpisodeTicks = 1e7;

/// One axis of a sweep (`sweep:` in a campaign): one or more parameters of the resolved
/// campaign, named by their paths (`robot.limits.zmp_y_m[1]`, `gtx3.servo.latency_s`,
/// `faults[0].pulse_s`, `faults[0].force_N.y.uniform[1]`), set to each of the axis's values; a
/// path written `-path` gets the value negated (`paths: [robot.limits.zmp_y_m[1],
/// -robot.limits.zmp_y_m[0]]` sweeps a symmetric limit ±v). `path: P` is `paths: [P]`. Values:
/// `values: [v1, v2, ...]` or `range: [lo, hi]` with `count: n` (n evenly spaced values, both ends
/// included). `scale: true` makes the values factors of the campaign's own value at each path, a
/// number or a distribution (every number of it: the random variable scaled); `values: [0.5, 1,
/// 2]` halves and doubles an IMU's two noise densities together, or a push's force range. `name`
/// labels the axis (default: its first path). The resolved form has name, paths, values and
/// scale (when true). engine/sweep.h runs the points.
struct SweepAxis {
  std::string name;
  std::vector<std::string> paths;
  std::vector<double> values;
  bool scale{false};

  template <class A>
  void Visit(A& a) {
    if constexpr (A::kLoading) {
      std::string path;
      a.Field("scale", scale);
      std::vector<double> range;
      std::int64_t count = 0;
      a.Field("name", name);
      a.Field("path", path);
      a.Field("paths", paths);
      a.Field("values", values);
      a.Field("range", range);
      a.Field("count", count, Range::Closed(0.0, 1e6));
      LoadSweepAxis(a.node(), path, range, count);
    } else {
      a.Field("name", name);
      a.Field("paths", paths);
      a.Field("values", values);
      if (scale) a.Field("scale", scale);
    }
  }
  /// Checks and completes what was read (one of path / paths; values, or range and count).
  void LoadSweepAxis(const ConfigNode& n, const std::string& path, const std::vector<double>& range,
                     std::int64_t count);
};

/// The plant option sections (plant_options, one per registered plant that has one, e.g.
/// `lipm:`) come from CampaignPlantOptions (engine/plants.h); each is a top-level key.
struct Campaign : CampaignPlantOptions {
  std::string name;
  std::string description;
  std::string plant{"lipm"};
  RobotRef robot;
  ControllerOptions controller;
  std::vector<GaitSegment> gait;
  double duration_s{20.0};
  std::int64_t episodes{100};
  std::uint64_t seed{0};
  RequirementsRef requirements;
  std::vector<FaultSpec> faults;
  /// Wall-clock budget of one episode [s]; 0 = none. An episode over budget is recorded with
  /// status "timeout" (the watchdog is the engine's only use of the wall clock).
  double episode_timeout_s{0.0};
  /// Sweep axes (engine/sweep.h): every point of their grid runs the campaign's episodes
  /// 0..episodes-1 with the same random streams (common random numbers).
  std::vector<SweepAxis> sweep;

  template <class A>
  void Visit(A& a) {
    a.Required("name", name);
    a.Field("description", description);
    if constexpr (A::kLoading) {
      a.Choice("plant", plant, PlantNames(), true);
    } else {
      a.Choice("plant", plant, {}, true);
    }
    for (auto& [key, options] : plant_options.sections()) a.Field(key.c_str(), options);
    a.Required("robot", robot);
    a.Field("controller", controller);
    a.Required("gait", gait);
    a.Field("duration_s", duration_s, Range::Positive());
    a.Field("episodes", episodes, Range::Closed(1.0, 1e12));
    a.Field("seed", seed, Range::Closed(0.0, 9.007199254740992e15));
    a.Required("requirements", requirements);
    a.Field("faults", faults);
    FieldUnlessDefault(a, "episode_timeout_s", episode_timeout_s, 0.0, Range::NonNegative());
    FieldUnlessDefault(a, "sweep", sweep, std::vector<SweepAxis>{});
  }

  /// The velocity command at time t (the first segment whose until_s exceeds t; the last one
  /// holds after its end).
  VelocityCommand CommandAt(double t_s) const;
};

/// Loads and fully validates a campaign file: every referenced file, every key, every range,
/// the fault channels against the plant's declared channels. Throws InputError.
Campaign LoadCampaign(const std::string& file);
/// Loads a resolved campaign (the manifest's config JSON). `origin` names it in errors.
Campaign LoadResolvedCampaign(const nlohmann::json& resolved, const std::string& origin);
/// The resolved campaign as JSON and its SHA-256 (the config hash).
nlohmann::json ResolvedJson(const Campaign& c);
std::string ConfigHash(const Campaign& c);

}  // namespace gaitproof
