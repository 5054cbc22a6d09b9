#pragma once
/// The one Monitor interface (docs/architecture.md §1, docs/monitors.md §4). A monitor observes
/// Truth once per control period, never changes what it watches, and latches a verdict: its worst
/// quantitative margin (signed, in its own unit; positive = satisfied, 0 passes), the time the
/// worst margin was first attained, and the time of the first violation.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "core/seam.h"

namespace gaitproof {

struct Verdict {
  std::string requirement_id;   ///< e.g. "ZMP-01"
  std::string monitor;          ///< e.g. "zmp_in_support_polygon"
  std::string unit{"m"};
  bool passed{true};            ///< worst_margin >= 0 and no latched failure
  double worst_margin{std::numeric_limits<double>::infinity()};
  double t_worst_s{0.0};
  std::optional<double> first_violation_s;
  double violation_duration_s{0.0};  ///< Σ Δt over samples with margin < 0
  double undefined_duration_s{0.0};  ///< samples with no defined margin (no support, NaN)
  double char_scale{1.0};            ///< characteristic scale for normalised margins
  long n_samples{0};
  std::string reason;                ///< for latched verdicts (fall reason, solver status)
};

/// Keeps the running minimum of a margin signal with its timing (STL robustness of
/// "always margin >= 0", docs/monitors.md §4). Shared by all monitors.
class MarginTracker {
 public:
  /// Records one sample at time t covering a period dt. A NaN margin is an undefined sample.
  void Observe(double t_s, double margin, double dt_s) {
    ObserveAt([t_s] { return t_s; }, margin, dt_s);
  }
  /// Observe with the time read by `time()` only when the sample needs it (a new worst margin or
  /// the first violation).
  template <class Time>
  void ObserveAt(Time time, double margin, double dt_s) {
    last_ = margin;
    if (std::isnan(margin)) {
      undefined_s_ += dt_s;
      return;
    }
    ++n_;
    if (margin < worst_) {
      worst_ = margin;
      t_worst_ = time();
    }
    if (margin < 0.0) {
      violation_s_ += dt_s;
      if (!first_violation_) first_violation_ = time();
    }
  }
  /// The last margin becomes NaN without recording a sample (a tick with no margin of its own).
  void ClearLast() { last_ = std::numeric_limits<double>::quiet_NaN(); }
  /// Records a sample with no defined margin (e.g. no support).
  void ObserveUndefined(double dt_s) {
    undefined_s_ += dt_s;
    last_ = std::numeric_limits<double>::quiet_NaN();
  }
  /// Fills the margin fields of `v` (and passed = worst >= 0 unless already failed).
  void FillVerdict(Verdict* v) const;
  double worst() const { return worst_; }
  long samples() const { return n_; }
  /// The margin of the last sample (NaN when it was undefined or before the first).
  double last() const { return last_; }

 private:
  double worst_{std::numeric_limits<double>::infinity()};
  double last_{std::numeric_limits<double>::quiet_NaN()};
  double t_worst_{0.0};
  std::optional<double> first_violation_;
  double violation_s_{0.0};
  double undefined_s_{0.0};
  long n_{0};
};

class Monitor {
 public:
  virtual ~Monitor() = default;
  /// Observes the plant's truth after a control period of length dt_s, with the command that
  /// was applied during it.
  virtual void Observe(const Truth& truth, const StepCommand& command, double dt_s) = 0;
  /// The verdict so far.
  virtual Verdict GetVerdict() const = 0;
  /// True once the monitor has latched a condition that ends the episode (a fall).
  virtual bool Terminal() const { return false; }
  /// True for a monitor whose failed verdict means the robot fell: the episode records its
  /// first violation as the fall time and its reason as the fall reason.
  virtual bool DetectsFall() const { return false; }
  /// The requirement margin of the last observed sample, in the verdict's unit (NaN when the
  /// sample had none). Its minimum over an episode is the verdict's worst_margin.
  virtual double LastMargin() const = 0;
  /// The margin of the last observed sample before the requirement's safety margin is
  /// subtracted, as computed (LastMargin() is this minus safety_margin_m; never reconstructed by
  /// adding it back): bit for bit the margin a monitor of the same kind and parameters with no
  /// safety margin gives. LastMargin() for a monitor without a safety margin.
  virtual double LastUnshiftedMargin() const { return LastMargin(); }
  /// Where LastUnshiftedMargin() is kept, for a reader that samples it every tick without a
  /// virtual call: the address of a value equal to LastUnshiftedMargin() after every Observe,
  /// valid for the monitor's life; null when the value is computed on each call.
  virtual const double* LastUnshiftedMarginSource() const { return nullptr; }
  /// How many ticks before the last observed one LastMargin() belongs to: 0 for a margin of
  /// the last tick; a formula with future windows emits each tick's margin a fixed number of
  /// ticks later (docs/requirements.md §3). Before that many ticks, LastMargin() is NaN.
  virtual std::int64_t MarginDelayTicks() const { return 0; }
  /// Receives a margin emitted at the end: the tick it belongs to (0 = the first Observe).
  using MarginSink = void (*)(void* context, std::int64_t tick, double margin);
  /// Called once after the last Observe (also when the episode stopped early): a monitor with a
  /// delay emits the margins of its last MarginDelayTicks() ticks, its windows cut at the end.
  virtual void Finish(MarginSink /*sink*/, void* /*context*/) {}
  /// True for a monitor that reads other monitors' margins of the same tick (a formula over
  /// their signals): the episode lets it observe after every monitor for which this is false.
  virtual bool ReadsOtherMonitors() const { return false; }
};

}  // namespace gaitproof
