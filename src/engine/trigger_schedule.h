#pragma once
/// The push faults of one episode (docs/architecture.md §2): when each push fault's trigger
/// fires, which occurrence that firing pushes (asked of the episode's FaultSource), and the
/// pushes put on the plant. Each trigger's form (TriggerSpec::PushForm) is decided once when the
/// episode starts; a tick only switches on it.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/plant.h"
#include "core/seam.h"
#include "engine/campaign.h"
#include "engine/scenario.h"

namespace gaitproof {

/// The step the controller is in, as the episode loop sees it at the start of each tick: its
/// step count and support side, when it exchanged, and the plant's exchange times (for the
/// mean step time).
class ControllerStep {
 public:
  /// Starts an episode at the feedback the controller was reset with.
  void Reset(const Feedback& fb) {
    step_ = fb.step_count;
    support_ = fb.support;
    exchange_t_s_ = 0.0;
    exchange_times_.clear();
  }
  /// The feedback of tick `t_s` (before any fault acts on it); true if the controller
  /// exchanged support since the previous tick.
  bool Observe(double t_s, const Feedback& fb, const Truth& truth) {
    const bool exchanged = fb.step_count != step_;
    if (exchanged) {
      exchange_t_s_ = t_s;
      exchange_times_.push_back(truth.t_s - truth.t_since_exchange_s);
    }
    step_ = fb.step_count;
    support_ = fb.support;
    return exchanged;
  }
  /// When the step the controller is in began: the plant's exchange time while the plant
  /// agrees with the controller on the step count (the LIPM, exactly); the tick at which the
  /// controller exchanged while the plant's own exchange still lags behind it (a multibody
  /// plant's contact detection), so that a phase means the same gait event on every plant.
  double StepStart(const Truth& tr) const {
    return tr.step_count == step_ ? tr.t_s - tr.t_since_exchange_s : exchange_t_s_;
  }
  std::int64_t step() const { return step_; }
  Side support() const { return support_; }
  /// The plant's exchange time at every exchange of the controller, in order.
  const std::vector<double>& exchange_times() const { return exchange_times_; }

 private:
  std::int64_t step_{0};
  Side support_{Side::kRight};
  double exchange_t_s_{0.0};
  std::vector<double> exchange_times_;
};

/// One push put on the plant, as the episode records it: its values and the gait event it met
/// (the controller's support side, step count and phase; the plant's too while they differ).
struct FiredPush {
  std::size_t fault{0};
  double t_s{0.0};
  PushValues values;
  double impulse_Ns{0.0};
  Side support{Side::kRight};
  double phase{0.0};
  std::int64_t step{0};
  bool plant_agrees{true};
  Side plant_support{Side::kRight};
  std::int64_t plant_step{0};
};

/// Evidence of a push fault: its first start and its largest force.
struct PushEvidence {
  std::optional<double> t_first_s;
  double max_force_N{0.0};
};

class TriggerSchedule {
 public:
  /// Starts an episode: the triggers of the present push faults (`present[i]`), and the
  /// occurrences with a start of their own that the source serves, recorded in `realised`.
  /// The references are kept until the episode ends.
  void Start(const Campaign& c, FaultSource& source, const std::vector<bool>& present, Scenario& realised);
  /// At the start of tick `t_s`: fires the triggers due (`exchanged`: the controller exchanged
  /// support since the last tick) and the occurrences whose start falls inside the tick; their
  /// pushes go on `plant`.
  void Tick(double t_s, const Feedback& fb, bool exchanged, const Truth& truth, const ControllerStep& step,
            Plant& plant);

  /// The sum of the pushes in effect at `t_s` (the trace's push columns), in the order given.
  Vec3 ForceAt(double t_s) const {
    Vec3 push = Vec3::Zero();
    for (const auto& a : active_)
      if (t_s >= a.t0 && t_s < a.t1) push += a.force_W;
    return push;
  }
  /// Whether a push acts during the tick [t_s, t_s + dt_s).
  bool ActiveDuring(double t_s, double dt_s) const {
    bool any = false;
    for (const auto& a : active_) any = any || (a.t0 < t_s + dt_s && a.t1 > t_s);
    return any;
  }
  const std::vector<FiredPush>& records() const { return records_; }
  /// Per fault of the campaign (empty for faults that are not pushes or not present).
  const std::vector<PushEvidence>& evidence() const { return evidence_; }

 private:
  enum class Form { kGaitState, kEveryStep, kEveryGaitCycle, kTimed };
  struct Trigger {
    std::size_t fault;
    Form form;
    const TriggerSpec* spec;
    bool once;        ///< kTimed: a single firing (at_s), else every period_s
    double period_s;
    std::int64_t occurrences{0};
    double next_time_s{0.0};
    bool done{false};
    bool gate_was_open{false};
  };
  /// An occurrence to fire when its start time comes.
  struct Pending {
    std::size_t fault;
    double t_start_s;
    PushValues values;
  };
  /// An occurrence to start at a phase of step `step` (its start is known once the step begins).
  struct StepBound {
    std::size_t fault;
    std::int64_t step;
    double phase;
    PushValues values;
  };
  struct Active {
    double t0, t1;
    Vec3 force_W;
  };

  void TickTrigger(Trigger& tr, double t, const Feedback& fb, bool exchanged, const Truth& truth,
                   const ControllerStep& step, Plant& plant);
  void Fires(Trigger& tr, double t_fire, const Truth& truth, double t_now, const ControllerStep& step, Plant& plant);
  void Fire(std::size_t fault, double t_start, const PushValues& values, const Truth& truth, double t_now,
            const ControllerStep& step, Plant& plant);

  FaultSource* source_{nullptr};
  Scenario* realised_{nullptr};
  double dt_s_{0.0};
  double duration_s_{0.0};
  double nominal_step_s_{0.0};
  std::vector<Trigger> triggers_;
  std::vector<Pending> pending_;
  std::vector<StepBound> step_bound_;
  std::vector<Active> active_;
  std::vector<FiredPush> records_;
  std::vector<PushEvidence> evidence_;
};

}  // namespace gaitproof
