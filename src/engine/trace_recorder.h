#pragma once
/// The per-tick trace of an episode (store/trace.h): one row per control tick, made of the
/// columns of TraceColumnSpecs() (each a name and the accessor that gives its value, defined
/// together so that a column cannot drift from its value), then one margin column per
/// requirement (written by the monitor bank, engine/monitor_bank.h), then every formula signal
/// (monitors/stl_signals.h) as the monitors saw it, then the scene columns the replay page draws
/// (SceneColumnSpecs(), both feet and the COM height) and the plant's own columns
/// (Plant::AppendTraceColumns: for the GTX-III its floating base and joint angles), both taken
/// at the start of the tick like the base columns (docs/replay.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/plant.h"
#include "core/requirements.h"
#include "core/robot_spec.h"
#include "core/seam.h"
#include "stl/stl.h"
#include "store/trace.h"

namespace gaitproof {

class StlSignalSampler;  // monitors/stl_signals.h

/// What one row's columns are read from: tick `t`'s feedback as the controller read it, the
/// command as the plant got it, the truth at the start of the tick, the pushes in effect; and
/// the quantities several columns share, computed once.
struct TraceTick {
  TraceTick(double t_s, const Feedback& feedback, const StepCommand& command, const Truth& truth_start,
            const Vec3& push_W);
  double t;
  const Feedback& fb;
  const StepCommand& cmd;
  const Truth& truth;
  Pose2 foot;   ///< the plant's support foot
  Vec2 com_W, vel_W, com_A, vel_A, zmp_A, cp_W, cp_A;
  Vec3 push;    ///< the sum of the pushes in effect [N]
};

/// One column of the trace: its name and its value in a row.
struct TraceColumnSpec {
  const char* name;
  double (*value)(const TraceTick&);
};
constexpr std::size_t kTraceBaseColumns = 34;
/// The columns every trace starts with, in order.
const std::array<TraceColumnSpec, kTraceBaseColumns>& TraceColumnSpecs();

constexpr std::size_t kTraceSceneColumns = 9;
/// The scene columns, which follow the formula signals, in order.
const std::array<TraceColumnSpec, kTraceSceneColumns>& SceneColumnSpecs();

/// The names of TraceColumnSpecs(), in order. A trace then has one column per requirement of
/// the campaign, MarginColumn(id), in the order of the requirement set: the monitor's margin at
/// the end of the tick (NaN where undefined), whose minimum is the verdict's worst_margin.
const std::vector<std::string>& TraceColumns();
std::string MarginColumn(const std::string& requirement_id);
/// The formula signals (monitors/stl_signals.h), which a trace carries as its last columns.
const std::vector<stl::Signal>& FormulaSignals();

class TraceRecorder {
 public:
  TraceRecorder();
  ~TraceRecorder();
  /// Starts an episode's trace into `trace` (none when null): columns set, rows cleared;
  /// `plant`, when given, adds its own columns last.
  void Start(Trace* trace, const RequirementSet& set, const RobotSpec& spec, const Plant* plant = nullptr);
  bool on() const { return trace_ != nullptr; }

  /// Begins the tick's row with its base columns, and takes its scene and plant columns (the
  /// plant of Start, at the start of the tick), which AddSignals appends.
  void AddRow(const TraceTick& tick);
  /// Appends the next requirement's margin to the current row.
  void AddMargin(double margin) { trace_->rows.back().push_back(margin); }
  /// Sets requirement `requirement`'s margin in the row of tick `tick` (ignored when that row
  /// does not exist).
  void SetMargin(std::int64_t tick, std::size_t requirement, double margin);
  /// Appends the formula signals as `truth` (after the tick) and `cmd` give them, then the
  /// row's scene and plant columns.
  void AddSignals(const Truth& truth, const StepCommand& cmd, double dt_s);

 private:
  Trace* trace_{nullptr};
  std::size_t width_{0};
  const Plant* plant_{nullptr};
  std::vector<double> tail_;  ///< the current row's scene and plant columns
  std::unique_ptr<StlSignalSampler> signals_;
};

}  // namespace gaitproof
