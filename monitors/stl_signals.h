#pragma once
/// The signals a formula requirement may name (docs/requirements.md §5), sampled from Truth
/// after each control tick: quantities of the state in {W}, the gait state, and the margin of
/// every registered monitor kind that names a signal (monitors/registry.h), computed by a
/// monitor of that kind with its default parameters (no safety margin: zmp_margin is the
/// signed distance of the ZMP to the support polygon, cp_margin the box capture margin of
/// docs/monitors.md §2.3 with N = 8).
///
///   time_s              s     Truth.t_s
///   com_x_m, com_y_m    m     COM in {W}                com_vx_mps, com_vy_mps  m/s  its velocity
///   com_height_m        m     COM height                cp_x_m, cp_y_m          m    capture point ξ in {W}
///   zmp_x_m, zmp_y_m    m     ZMP / COP in {W}          tilt_rad                rad  Truth.tilt_rad
///   t_since_exchange_s  s     time since the last support exchange
///   support             flag  λ: +1 right foot supports, −1 left
///   push_active         flag  1 while a push acts during the tick, else 0
///   steps               1     support exchanges since the start
///   <monitor signal>    unit  e.g. zmp_margin [m], cp_margin [m], fall_margin [1], solver_margin [1]
///
/// A replayed trace (store/trace.h) carries every signal as a column of that name.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/monitor.h"
#include "core/robot_spec.h"
#include "stl/stl.h"

namespace gaitproof {

/// Every signal, in column order.
const std::vector<stl::Signal>& StlSignals();
/// The index in StlSignals() of the margin signal of monitor kind `kind`; −1 when it has none.
int MarginSignalIndex(const std::string& kind);

/// Samples the signals once per tick, allocation-free after construction.
class StlSignalSampler {
 public:
  /// Samples the signals whose indices are in `used` (all of them when empty), except the
  /// margins in `provided`: pairs (signal index, a monitor whose LastUnshiftedMargin() is that
  /// signal, observed before Observe is called).
  StlSignalSampler(const RobotSpec& spec, const std::vector<int>& used,
                   const std::vector<std::pair<int, const Monitor*>>& provided = {});
  ~StlSignalSampler();
  void Observe(const Truth& truth, const StepCommand& command, double dt_s) {
    double* v = values_.data();
    // Quantities stored in Truth are read through member pointers, the others computed.
    for (const auto& [index, field] : doubles_) v[index] = truth.*field;
    for (const auto& [index, field] : flags_) v[index] = static_cast<double>(truth.*field);  // 1 or 0
    if (observe_rest_) ObserveRest(truth, command, dt_s);
    for (const auto& [index, source] : provided_sources_) v[index] = *source;
    for (const auto& [index, monitor] : provided_calls_) v[index] = monitor->LastUnshiftedMargin();
  }
  /// Back to the state of a new sampler with the same signals and `provided` (the same
  /// signals, in the same order, as given at construction; other monitors).
  void Restart(const std::vector<std::pair<int, const Monitor*>>& provided);
  /// One value per signal of StlSignals() (NaN for those not sampled).
  const double* values() const { return values_.data(); }
  std::size_t size() const { return values_.size(); }

 private:
  void MakeMargins();
  void ResolveProvided();
  void ObserveRest(const Truth& truth, const StepCommand& command, double dt_s);
  const RobotSpec* spec_;
  std::vector<int> used_;
  std::vector<double> values_;
  std::vector<int> quantities_;  // the Truth quantities sampled (all, or the used ones) not below
  std::vector<std::pair<int, const double Truth::*>> doubles_;  // those stored in Truth as a double
  std::vector<std::pair<int, const bool Truth::*>> flags_;      // those stored as a flag (1 or 0)
  bool observe_rest_{false};     // quantities_ or margins_ not empty
  std::vector<std::pair<int, std::unique_ptr<Monitor>>> margins_;
  std::vector<std::pair<int, const Monitor*>> provided_;
  // provided_, split: the margins read through LastUnshiftedMarginSource() (no virtual call per
  // tick) and those read by calling LastUnshiftedMargin().
  std::vector<std::pair<int, const double*>> provided_sources_;
  std::vector<std::pair<int, const Monitor*>> provided_calls_;
};

/// The signals of one episode for every formula of a requirement set, sampled once per tick
/// (the first formula monitor to observe a tick samples it; the others read the same values).
class StlSignalHub {
 public:
  StlSignalHub(const RobotSpec& spec, const std::vector<int>& used,
               const std::vector<std::pair<int, const Monitor*>>& provided = {})
      : sampler_(spec, used, provided) {}
  const double* Sample(const Truth& truth, const StepCommand& command, double dt_s) {
    if (!(truth.t_s == last_t_s_)) {
      sampler_.Observe(truth, command, dt_s);
      last_t_s_ = truth.t_s;
    }
    return sampler_.values();
  }

 private:
  StlSignalSampler sampler_;
  double last_t_s_{std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace gaitproof
