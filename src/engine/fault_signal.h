#pragma once
/// Signal faults: one ChannelFault applied to one sampled vector signal, with the evidence that
/// it took effect. Used by the engine for the seam channels it owns (feedback.*, command.*);
/// plants apply the faults of their own channels themselves (Plant::AddChannelFault).
///
/// A FaultSignal is per-episode state (its own delay line, last values and noise stream):
/// build a new one for every episode, so nothing leaks from one episode into the next.
///
/// Types and the layout of ChannelFault::value (n = the signal's dimension):
///   off | dropout   []            y = 0
///   stuck           []            y = x(t⁻): the last sample before the fault became active
///   bias            [b_1..b_n]    y = x + b
///   scale           [k_1..k_n]    y = k ⊙ x
///   noise           [σ_1..σ_n]    y = x + σ ⊙ N(0, 1), a fresh draw per sample
///   delay           [d]           y = x(t − d) (the newest sample not newer than t − d; the
///                                 oldest one until the line holds d seconds), d ≥ 0 [s]
///   intermittent    [P, duty]     lost during the first duty·P of every period P counted from
///                                 activation: the consumer keeps the last delivered sample
///   non_finite      []            y = NaN
/// The fault acts on samples with t ∈ [t_start_s, t_end_s) whose `gate` (an extra condition
/// such as a gait state, supplied by the caller) is true.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/plant.h"
#include "core/random.h"

namespace gaitproof {

class FaultSignal {
 public:
  /// The types above, in order.
  static const std::vector<std::string>& Types();
  /// The number of values `type` takes for a signal of `dimension` components.
  static std::size_t ParameterCount(const std::string& type, std::size_t dimension);
  /// Throws InputError naming the channel when the type is unknown or the values do not fit.
  static void Check(const ChannelFault& fault, std::size_t dimension);

  /// `noise` is the stream of the noise type's draws (unused by the other types).
  FaultSignal(ChannelFault fault, std::size_t dimension, std::size_t fault_index, RandomStream noise);

  /// Transforms the sample `x[0..dimension)` taken at `t_s`, in place. Call once per sample,
  /// with non-decreasing times. Records evidence when the output differs from the input.
  void Apply(double t_s, double* x, bool gate = true);

  const ChannelFault& fault() const { return fault_; }
  /// Whether the fault acted on the last sample.
  bool active() const { return active_; }
  /// First sample time at which the fault acted (whether or not it changed the value).
  std::optional<double> t_open_s() const { return t_open_s_; }
  const FaultEvidence& evidence() const { return evidence_; }

 private:
  void Remember(double t_s, const double* x);
  const double* Delayed(double t_s) const;

  enum class Kind { kOff, kStuck, kBias, kScale, kNoise, kDelay, kIntermittent, kNonFinite };

  ChannelFault fault_;
  Kind kind_{Kind::kOff};
  std::size_t n_;
  RandomStream noise_;
  FaultEvidence evidence_;
  std::optional<double> t_open_s_;
  bool active_{false};
  bool have_last_{false};
  std::vector<double> clean_, last_clean_, last_out_, stuck_;
  // Delay line: a ring of (time, sample) with `count_` entries from `head_`.
  std::vector<double> ring_t_, ring_x_;
  std::size_t head_{0}, count_{0};
};

}  // namespace gaitproof
