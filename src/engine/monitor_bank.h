#pragma once
/// The monitors of one runner's episodes (docs/architecture.md §2): one per requirement of the
/// campaign's set, in its order. The monitor kinds are made again for each episode; the
/// formulas (monitors/stl_requirement.h) are compiled and their group made once, at the bank's
/// construction, and reset for each episode. Formulas read the other monitors' margins of the
/// same tick, so they observe last; only a monitor kind can end an episode (a fall).
#include <cstdint>
#include <memory>
#include <vector>

#include "core/monitor.h"
#include "core/requirements.h"
#include "core/robot_spec.h"

namespace gaitproof {

struct CompiledRequirementSet;  // monitors/registry.h
class StlRequirementGroup;      // monitors/stl_requirement.h
class TraceRecorder;            // engine/trace_recorder.h

class MonitorBank {
 public:
  /// Compiles the set's formulas for the control period `dt_s` (InputError naming the
  /// requirement for one that does not compile). `set` and `spec` are kept by reference.
  MonitorBank(const RequirementSet& set, const RobotSpec& spec, double dt_s);
  ~MonitorBank();

  /// Starts an episode: new monitor kinds, the formulas reset.
  void Start();
  /// Every monitor observes the tick's outcome; true when one latched a terminal condition.
  bool Observe(const Truth& truth, const StepCommand& cmd, double dt_s);
  /// The tick's margins into the trace: each monitor's margin in the row of tick `tick`, a
  /// delayed margin (MarginDelayTicks) into the row of the tick it belongs to.
  void RecordMargins(TraceRecorder& trace, std::int64_t tick) const;
  /// At the episode's end: monitors with a delayed margin emit their last ones (windows cut at
  /// the end) into `trace` (nothing when it records none).
  void Finish(TraceRecorder& trace);

  /// Requirement i's monitor of this episode, in the set's order.
  const std::vector<Monitor*>& monitors() const { return monitors_; }

 private:
  const RequirementSet& set_;
  const RobotSpec& spec_;
  std::unique_ptr<CompiledRequirementSet> compiled_;
  std::unique_ptr<StlRequirementGroup> formulas_;  ///< null when the set has no formula
  std::vector<std::unique_ptr<Monitor>> owned_;    ///< the monitor kinds (null for a formula)
  std::vector<Monitor*> monitors_;                 ///< every requirement's
  std::vector<Monitor*> observe_order_;            ///< the monitor kinds, in the set's order
};

}  // namespace gaitproof
