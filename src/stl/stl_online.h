#pragma once
/// Online robustness of a formula (stl/stl.h), one sample per control tick, allocation-free
/// after construction (docs/requirements.md §3).
///
/// Every node is a stream operator that emits its robustness at sample i as soon as the inputs
/// it needs have arrived: a future operator with window [a, b] a fixed b samples after its
/// operand, a past operator at once. The formula's output is therefore delayed by Delay()
/// samples; Close() ends the input and emits the remaining outputs with their windows cut at
/// the end of the trace, so that the outputs equal EvaluateOffline's exactly. Windowed min and
/// max use a monotone deque (O(1) amortised per sample), until and since a two-stack window
/// aggregate of (φ, ψ) pairs (O(1) amortised).
///
/// The evaluated node is the formula's verdict body when the formula is `always φ` (unbounded):
/// the body's robustness at each sample is the requirement's margin signal. An unbounded future
/// operator anywhere else is refused (InputError naming it and its column).
#include <cstdint>
#include <memory>
#include <vector>

#include "stl/stl.h"
#include "stl/stl_window.h"

namespace gaitproof::stl {

enum class FastKind : std::uint8_t;  // a steady step's kind (stl_online.cc)

class OnlineEvaluator {
 public:
  /// Receives one output: the robustness of the evaluated node at sample `index`.
  using Sink = void (*)(void* context, std::int64_t index, double value);

  /// `f` must be discretised. Throws InputError for an unbounded future operator.
  explicit OnlineEvaluator(const Formula& f);
  ~OnlineEvaluator();
  OnlineEvaluator(const OnlineEvaluator&) = delete;
  OnlineEvaluator& operator=(const OnlineEvaluator&) = delete;

  /// Back to an empty trace (keeps every buffer).
  void Reset();
  /// Appends sample n (the next index): `values[s]` is signal s (indexed as in the signal list
  /// the formula was parsed against; only the used signals are read). Emits at most one output.
  void Push(const double* values, Sink sink, void* context) {
    double v;
    if (Push(values, &v)) sink(context, n_ - 1 - delay_, v);
  }
  /// The same, returning the output instead: true when this sample completes one, the
  /// robustness of the evaluated node at sample Samples() − 1 − Delay(), in *out.
  bool Push(const double* values, double* out) {
    if (n_ < warm_) return PushGeneral(values, out);
    *out = PushSteady(values);
    return true;
  }
  /// Push once Steady(): every push then completes one output, returned.
  double PushSteady(const double* values) {
    return runner_(steady_data_, steady_count_, n_++, values, registers_);
  }
  /// Ends the trace: emits every output not yet emitted, in index order.
  void Close(Sink sink, void* context);

  /// Samples between an input and the output for the same index.
  std::int64_t Delay() const { return delay_; }
  /// The node evaluated (the verdict body, or the root).
  int Evaluated() const { return top_; }
  /// Samples pushed since Reset.
  std::int64_t Samples() const { return n_; }
  /// True once the pushes run the steady-state steps (every node past its start-up).
  bool Steady() const { return n_ >= warm_; }
  /// For tests: false makes every push run the general steps (the same outputs, bit for bit).
  void UseSteadyState(bool on) {
    CatchUp();  // the steady pushes so far counted before the rule changes
    warm_ = on ? steady_warm_ : INT64_MAX;
  }

 private:
  struct Stream;
  struct Step;
  void Run(bool closing, Sink sink, void* context);
  bool PushGeneral(const double* values, double* out);
  void CatchUp();

 public:
  // Implementation (stl_online.cc). Once every node is past its start-up (n_ >= warm_), each
  // node emits one output per sample: the steps run without the tests of has_ and without the
  // per-stream counters, which Close brings up to date (every push at or past warm_ since
  // caught_ was a steady push), by a kernel chosen at
  // construction for the formula's shape (runner_).
  struct Fast;
  using Runner = double (*)(const Fast* program, std::size_t count, std::int64_t n, const double* values,
                            double* registers);

 private:
  // Construction, in this order: the nodes evaluated, their streams, then one step per
  // operator (its general Step and, when it has one, its steady Fast, folded where possible).
  struct Build;
  void SelectNodes();
  void MakeStreams();
  void AddStep(int k, Build* b);
  void AddSteadyStep(const Node& n, const Step& st, std::int64_t lag, Build* b);
  static bool SteadyKind(const Node& n, FastKind* kind, std::int64_t* start);
  void FoldSteadyStep(const Node& n, const Fast& fs, const Build& b);
  static Runner ChooseRunner(const std::vector<Fast>& program);
  Runner runner_{nullptr};
  const Fast* steady_data_{nullptr};  // steady_program_.data(), .size(); value_.data()
  std::size_t steady_count_{0};
  double* registers_{nullptr};
  Formula f_;
  int top_;
  std::int64_t delay_;
  std::int64_t n_{0};
  std::vector<std::unique_ptr<Stream>> streams_;  // one per node, children first
  std::vector<int> order_;                        // nodes of the evaluated subtree, children first
  // Push runs `program_`, the nodes of order_ flattened, each emitting at most one output per
  // sample into its register; only an operand that waits for the other operand of a binary
  // operator (a shorter horizon) goes through its stream's queue. Close runs the general Run.
  // The atoms come first in value_ and has_, computed by a loop of their own; program_ holds the
  // other nodes.
  struct Atom {
    int signal;
    bool greater;
    double constant;
    Stream* s;
  };
  std::vector<Atom> atoms_;
  std::vector<Step> program_;
  std::vector<double> value_;  // per atom, then per step: the output of this sample
  std::vector<char> has_;      // per atom (always 1), then per step: whether it emitted one
  std::vector<Fast> steady_program_;  // program_ specialised for the steady state
  std::int64_t warm_{INT64_MAX};      // pushes after which every node emits once per push
  std::int64_t steady_warm_{INT64_MAX};  // warm_ when the steady state is in use
  std::int64_t caught_{0};            // Samples() when CatchUp last counted the steady pushes
};

}  // namespace gaitproof::stl
