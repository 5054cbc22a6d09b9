#pragma once
/// A formula requirement (`stl:` in a requirement set, docs/requirements.md §4): the monitor
/// that evaluates the formula online over the signals of monitors/stl_signals.h.
///
/// For `always φ` (an outermost unbounded always) the margin signal is ρ(φ, t) at every tick, and
/// the verdict is that of every built-in monitor (core/monitor.h MarginTracker): worst margin =
/// ρ(always φ) at the first sample over the defined samples, its time, the first violation,
/// time in violation, undefined time. Any other formula gives one margin, ρ at the first
/// sample. A future window delays the margin by MarginDelayTicks() ticks; Finish() emits the
/// last ones with the windows cut at the end of the episode, so the verdict equals the offline
/// robustness over the replayed trace (`gaitproof stl check`). Unit: the atoms' common unit or
/// "mixed"; char_scale: Requirement::char_scale.
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "stl/stl.h"
#include "stl/stl_online.h"
#include "monitors/stl_signals.h"

namespace gaitproof {

/// Parses and discretises requirement `r`'s formula against StlSignals() and checks it can run
/// online. Throws InputError "requirement '<id>': column <c>: <what was expected>".
stl::Formula CompileRequirementFormula(const Requirement& r, const std::map<std::string, double>& constants,
                                       double period_s);

/// At load: every formula of the set read from `set_node` parses against StlSignals() and the
/// set's constants; throws InputError naming the file, the line, the key, the id and the column.
void CheckFormulaSyntax(const ConfigNode& set_node, const RequirementSet& set);
/// Once the control period is known: every formula's bounds are whole control periods' worth
/// and it can run online; throws InputError "<origin>: key 'requirements[i].stl': ...".
void CheckFormulaBounds(const RequirementSet& set, double period_s, const std::string& origin);

/// The times of the last samples of an episode, for formula monitors that emit a tick's margin a
/// fixed number of ticks after it (one ring for every formula of a set).
class SampleTimes {
 public:
  /// Keeps at least the last `keep` times.
  explicit SampleTimes(std::size_t keep = 1);
  void Reset();
  void Push(double t_s) {
    t_[static_cast<std::size_t>(n_) & mask_] = t_s;
    ++n_;
  }
  /// Samples pushed since Reset.
  std::int64_t size() const { return n_; }
  /// The time of sample `i` (0 = the first pushed), one of the last `keep` pushed.
  double At(std::int64_t i) const { return t_[static_cast<std::size_t>(i) & mask_]; }

 private:
  std::vector<double> t_;  // a power of two of slots
  std::size_t mask_;
  std::int64_t n_{0};
};

class StlRequirementMonitor final : public Monitor {
 public:
  /// `hub`: the episode's shared signals (MakeMonitors makes one per set); null: its own.
  StlRequirementMonitor(const Requirement& requirement, const std::map<std::string, double>& constants,
                        const RobotSpec& spec, double period_s, std::shared_ptr<StlSignalHub> hub = nullptr);
  /// With `formula` = CompileRequirementFormula(requirement, ...) done beforehand and the
  /// episode's shared signals `hub` (not null).
  StlRequirementMonitor(const Requirement& requirement, const stl::Formula& formula,
                        std::shared_ptr<StlSignalHub> hub);
  ~StlRequirementMonitor() override;
  StlRequirementMonitor(const StlRequirementMonitor&) = delete;  // times_ may point at own_times_
  StlRequirementMonitor& operator=(const StlRequirementMonitor&) = delete;
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) override;
  /// Observe's work on the tick's signals `values` (StlSignals() order), the tick's time pushed
  /// to the monitor's SampleTimes (UseTimes) before.
  void ObserveValues(const double* values, double dt_s) {
    if (finished_) return;
    dt_s_ = dt_s;
    // OnMargin's work for an output of this tick, without the call through the sink.
    double value;
    if (!eval_->Push(values, &value)) {
      tracker_.ClearLast();
      return;
    }
    const std::int64_t index = eval_->Samples() - 1 - eval_->Delay();
    if (!over_body_ && index > 0) {
      tracker_.ClearLast();
      return;
    }
    tracker_.Observe(times_->At(index), value, dt_s);  // LastMargin() = value
  }
  /// True when the next ObserveValues may run its steady form (StlRequirementGroup): the
  /// evaluator is in its steady state (every push completes an output) and the margin is the
  /// body of an outermost always.
  bool SteadyReady() const { return over_body_ && !finished_ && eval_->Steady(); }
  /// The sample times this monitor reads from now on: kept for at least Delay() + 1 samples and
  /// pushed once per tick before ObserveValues (a StlRequirementGroup's); by default its own,
  /// pushed by Observe.
  void UseTimes(const SampleTimes* times) { times_ = times ? times : &own_times_; }
  /// Back to the state of a new monitor (before the first Observe), keeping every buffer.
  void Reset();
  Verdict GetVerdict() const override;
  double LastMargin() const override { return tracker_.last(); }
  std::int64_t MarginDelayTicks() const override { return eval_->Delay(); }
  void Finish(MarginSink sink, void* context) override;
  bool ReadsOtherMonitors() const override { return true; }

 private:
  friend class StlRequirementGroup;
  static void OnMargin(void* self, std::int64_t index, double value);
  std::string id_;
  std::string text_;
  std::string reason_;  // "stl{<text>} delay_ticks=<d>"
  std::string unit_;
  double char_scale_;
  stl::Formula formula_;
  std::unique_ptr<stl::OnlineEvaluator> eval_;
  std::shared_ptr<StlSignalHub> hub_;
  bool over_body_;             // the margin signal is the body of an outermost always
  SampleTimes own_times_;        // the last Delay() + 1 sample times, pushed by Observe
  const SampleTimes* times_;     // own_times_ or the group's
  double dt_s_{0.0};
  MarginTracker tracker_;  // its last() is LastMargin()
  bool finished_{false};
  MarginSink finish_sink_{nullptr};
  void* finish_context_{nullptr};
};

/// Every formula of a requirement set, for the episodes of one runner: made once, reset at the
/// start of each episode (no state of an earlier episode is left), observed by one call per
/// tick that samples the signals once and runs each formula's monitor without a virtual call.
class StlRequirementGroup {
 public:
  /// `formulas[i]`: requirement i's compiled formula (root −1 for a monitor kind); `used`: the
  /// signals the formulas read; `provided`: (signal, requirement index) of the set's monitors
  /// whose LastUnshiftedMargin() is that signal (CompiledRequirementSet).
  StlRequirementGroup(const RequirementSet& set, const RobotSpec& spec, const std::vector<stl::Formula>& formulas,
                      const std::vector<int>& used, const std::vector<std::pair<int, std::size_t>>& provided);
  ~StlRequirementGroup();
  /// Starts an episode: `monitors[i]` is requirement i's monitor of this episode for every
  /// requirement that is not a formula (null for a formula).
  void Start(const std::vector<std::unique_ptr<Monitor>>& monitors);
  /// After every other monitor of the set has observed the tick, before any formula monitor's
  /// Finish.
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) {
    times_.Push(truth.t_s);
    sampler_.Observe(truth, command, dt_s);
    const double* values = sampler_.values();
    if (steady_ && dt_s == steady_dt_s_) {
      // Every formula's ObserveValues in its steady form: each push completes the output of
      // sample n − lag, recorded at that sample's time (dt_s_ is the monitors' already).
      const std::int64_t n = times_.size();
      for (const SteadyEntry& e : steady_entries_) {
        const double value = e.eval->PushSteady(values);
        e.tracker->ObserveAt([&] { return times_.At(n - e.lag); }, value, dt_s);
      }
      return;
    }
    bool steady = true;
    for (StlRequirementMonitor* m : active_) {
      m->ObserveValues(values, dt_s);
      steady = steady && m->SteadyReady();
    }
    steady_ = steady;
    steady_dt_s_ = dt_s;
  }
  /// Requirement i's formula monitor (null for a monitor kind).
  StlRequirementMonitor* monitor(std::size_t i) const { return monitors_[i].get(); }
  /// For tests: true while Observe runs the formulas' steady form.
  bool InSteadyForm() const { return steady_; }

 private:
  std::vector<std::unique_ptr<StlRequirementMonitor>> monitors_;  // per requirement
  std::vector<StlRequirementMonitor*> active_;                    // the formulas, in the set's order
  std::vector<std::pair<int, std::size_t>> provided_index_;
  std::vector<std::pair<int, const Monitor*>> provided_;
  StlSignalSampler sampler_;
  SampleTimes times_;  // every formula's sample times
  // Once every formula is SteadyReady(), Observe runs their steady form while dt stays the same.
  struct SteadyEntry {
    stl::OnlineEvaluator* eval;
    MarginTracker* tracker;
    std::int64_t lag;  // Delay() + 1
  };
  std::vector<SteadyEntry> steady_entries_;  // per formula, in the set's order
  bool steady_{false};
  double steady_dt_s_{0.0};
};

}  // namespace gaitproof
