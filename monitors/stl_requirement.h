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
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "core/stl.h"
#include "core/stl_online.h"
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
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) override;
  Verdict GetVerdict() const override;
  double LastMargin() const override { return last_; }
  std::int64_t MarginDelayTicks() const override { return eval_->Delay(); }
  void Finish(MarginSink sink, void* context) override;
  bool ReadsOtherMonitors() const override { return true; }

 private:
  static void OnMargin(void* self, std::int64_t index, double value);
  std::string id_;
  std::string text_;
  std::string unit_;
  double char_scale_;
  stl::Formula formula_;
  std::unique_ptr<stl::OnlineEvaluator> eval_;
  std::shared_ptr<StlSignalHub> hub_;
  bool over_body_;             // the margin signal is the body of an outermost always
  std::vector<double> times_;  // ring of the last Delay() + 1 sample times
  std::size_t next_time_{0};   // the slot of the next sample
  double dt_s_{0.0};
  MarginTracker tracker_;
  double last_;
  bool finished_{false};
  MarginSink finish_sink_{nullptr};
  void* finish_context_{nullptr};
};

}  // namespace gaitproof
