#pragma once
/// Scenarios as data (docs/scenarios.md): everything an episode draws, as values.
///
/// An episode asks a FaultSource for every random value it uses: whether each fault of the
/// campaign is present, each channel fault's parameters, and the values of each push occurrence
/// its trigger fires. Two sources implement it:
///
///   SampledFaults(campaign, index)    today's draws: Philox streams keyed (seed, index,
///                                     "fault/<i>/..."), bit for bit as in every earlier build;
///   ExplicitFaults(campaign, scenario) values chosen by a caller (a search, a sweep, a user's
///                                     own program, or a row read back from a database).
///
/// The episode records what it was served as a Scenario (the realised scenario); the store
/// keeps it beside the episode's row, so any episode, sampled or chosen, replays from its row.
///
/// Push occurrences. Occurrence k of push fault i is the k-th firing of that fault's trigger.
/// An explicit occurrence may move its start:
///   start.kind = trigger     at the firing (as sampled)
///   start.kind = phase       at t_exchange + phase·T_nominal, where t_exchange is the support
///                            exchange that began the step in which the trigger fired
///                            (paper_lipm.yaml: phase φ of the first push starts at 4.8 + 0.8·φ s)
///   start.kind = at_time     at t_s, independent of the trigger (does not consume a firing)
///   start.kind = step_phase  at phase·T_nominal after the exchange that begins step `step`
///                            (step count), independent of the trigger
/// A trigger firing beyond the explicit occurrences listed pushes nothing, so a scenario with
/// one occurrence is one push per episode.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/plant.h"
#include "core/random.h"
#include "core/types.h"

namespace gaitproof {

struct Campaign;

/// The values of one push occurrence (the pure inputs of PushPieces).
struct PushValues {
  Vec3 force_W{0.0, 0.0, 0.0};  ///< peak force through the COM / on the torso, {W} [N]
  double duration_s{0.0};       ///< pulse length [s], > 0
  std::string profile{"rect"};  ///< "rect" or "half_sine"
  /// An envelope-relative push's multiple of the envelope's boundary (impulse_envelope), kept
  /// as a record of the draw (the force above is what acts).
  std::optional<double> envelope_k{};
};

/// When an occurrence starts (see the header comment).
struct PushStart {
  enum class Kind { kTrigger, kPhase, kAtTime, kStepPhase };
  Kind kind{Kind::kTrigger};
  double t_s{0.0};        ///< kAtTime [s]
  double phase{0.0};      ///< kPhase, kStepPhase: fraction of the nominal step time, [0, 1)
  std::int64_t step{0};   ///< kStepPhase: the step count of the step it falls in
  bool Independent() const { return kind == Kind::kAtTime || kind == Kind::kStepPhase; }
};

struct PushOccurrence {
  PushValues values;
  PushStart start;
};

/// What one fault of the campaign draws in an episode.
struct FaultDraw {
  bool present{true};
  /// A channel fault's parameters (ChannelFault::value: bias offsets, scale factors, noise
  /// std, {delay_s}, {period_s, duty}; empty for off/stuck/non_finite).
  std::vector<double> value;
  /// A push fault's occurrences, in firing order (explicit: those to fire; realised: those
  /// that fired).
  std::vector<PushOccurrence> pushes;
};

/// The key of an episode's process noise: the plant's own stream (sensor noise, per-episode
/// biases) and noise faults' sample streams are RandomStream(seed, index, purpose). A sampled
/// episode's key is (campaign seed, episode index).
struct NoiseKey {
  std::uint64_t seed{0};
  std::uint64_t index{0};
};

/// Everything an episode draws, as values: one FaultDraw per fault of the campaign, in order,
/// and the noise key.
struct Scenario {
  NoiseKey noise;
  std::vector<FaultDraw> faults;
};

nlohmann::json ScenarioToJson(const Scenario& s);
/// Parses a scenario; throws InputError naming `origin` and the key (shape only: ranges are
/// ValidateScenario's).
Scenario ScenarioFromJson(const nlohmann::json& j, const std::string& origin);

/// Checks `s` against the campaign: one draw per fault, values of the fault's type and
/// dimension, every value inside the support of the campaign's distribution for it (the
/// SearchBox), durations > 0, phases in [0, 1), times finite and >= 0. Throws InputError naming
/// `origin` and the field (e.g. "faults[0].pushes[2].force_N.y: 12.5 is outside [-10, 10]").
void ValidateScenario(const Campaign& c, const Scenario& s, const std::string& origin);

/// One searchable dimension: a value's key in a scenario, and the support of the campaign's
/// distribution for it ([lo, hi]; lo == hi for a fixed value; `choices` non-empty for a
/// choice distribution, whose support is that set; an infinite bound for an untruncated one).
struct ParameterRange {
  std::string key;      ///< e.g. "faults[0].pushes[k].force_N.x", "faults[1].value[0]"
  double lo{0.0};
  double hi{0.0};
  std::string unit;     ///< "N", "s", "Ns", "deg", "1" or the channel's unit
  std::vector<double> choices;
  /// The campaign's distribution over the range: "fixed", "uniform" (on [lo, hi]), "normal"
  /// (mean, std; truncated to [lo, hi]) or "choice" (uniform over `choices`).
  std::string distribution{"fixed"};
  double mean{0.0};  ///< normal
  double std{0.0};   ///< normal
  /// A channel fault's vector drawn once for every component: this value equals component 0's.
  bool broadcast{false};
  bool Fixed() const { return lo == hi; }
  bool Contains(double v) const;
};

/// The search box of one fault: per push occurrence, or once for a channel fault.
struct FaultBox {
  std::size_t fault{0};
  std::string channel;
  std::string type;
  bool optional{false};              ///< 0 < probability < 1: present is a free choice
  bool push{false};
  /// Push: "polar" when the campaign gives magnitude_N / impulse_Ns with direction_deg (the
  /// ranges are of those), else "cartesian" (the ranges are of force_N.x/y/z).
  std::string push_form;
  std::vector<ParameterRange> ranges;   ///< push: per occurrence; channel: the values
  nlohmann::json ToJson() const;
};

/// The support of every distribution of the campaign, fault by fault: the box a search may
/// choose from and the ranges ValidateScenario checks.
std::vector<FaultBox> SearchBox(const Campaign& c);
nlohmann::json SearchBoxJson(const Campaign& c);

/// The constant-force pieces of a push that starts at t_start_s: one piece for a rectangular
/// profile, eight midpoint pieces scaled to the exact half-sine impulse otherwise.
std::vector<Push> PushPieces(const PushValues& v, double t_start_s);
/// The impulse of a push [N·s]: |F|·d (rect) or |F|·d·2/π (half-sine).
double PushImpulse(const PushValues& v);
/// The force of a polar push: `peak` [N] along azimuth `azimuth_rad` in {W} (0 = +x, π/2 = +y)
/// and elevation `elevation_rad`.
Vec3 PolarForce(double peak_N, double azimuth_rad, double elevation_rad);
/// The peak force that gives `impulse_Ns` with this profile and duration.
double PeakForForImpulse(double impulse_Ns, double duration_s, const std::string& profile);

/// The episode asks this for every value it would otherwise draw. One source serves one
/// episode; it is called from the thread that runs the episode.
class FaultSource {
 public:
  virtual ~FaultSource() = default;
  virtual NoiseKey Noise() const = 0;
  /// Whether fault `i` acts in this episode.
  virtual bool Present(std::size_t i) = 0;
  /// Channel fault `i`'s parameters (`dimension` as DrawChannelFault's).
  virtual std::vector<double> ChannelValues(std::size_t i, std::size_t dimension) = 0;
  /// The occurrence for the k-th firing of push fault i's trigger; nullopt: that firing pushes
  /// nothing. Its start is kTrigger or kPhase.
  virtual std::optional<PushOccurrence> TriggeredPush(std::size_t i, std::int64_t k) = 0;
  /// Push fault i's occurrences with a start of their own (kAtTime, kStepPhase).
  virtual std::vector<PushOccurrence> IndependentPushes(std::size_t i) = 0;
};

/// Today's draws from (campaign seed, index).
class SampledFaults final : public FaultSource {
 public:
  SampledFaults(const Campaign& c, std::int64_t index) : c_(c), index_(index) {}
  NoiseKey Noise() const override;
  bool Present(std::size_t i) override;
  std::vector<double> ChannelValues(std::size_t i, std::size_t dimension) override;
  std::optional<PushOccurrence> TriggeredPush(std::size_t i, std::int64_t k) override;
  std::vector<PushOccurrence> IndependentPushes(std::size_t) override { return {}; }

 private:
  const Campaign& c_;
  std::int64_t index_;
};

/// Values given by the caller. The scenario must have passed ValidateScenario.
class ExplicitFaults final : public FaultSource {
 public:
  ExplicitFaults(const Campaign& c, const Scenario& s);
  NoiseKey Noise() const override { return s_.noise; }
  bool Present(std::size_t i) override { return s_.faults[i].present; }
  std::vector<double> ChannelValues(std::size_t i, std::size_t) override { return s_.faults[i].value; }
  std::optional<PushOccurrence> TriggeredPush(std::size_t i, std::int64_t k) override;
  std::vector<PushOccurrence> IndependentPushes(std::size_t i) override;

 private:
  const Scenario& s_;
  std::vector<std::vector<std::size_t>> triggered_;  ///< per fault: indices of firing-bound occurrences
};

}  // namespace gaitproof
