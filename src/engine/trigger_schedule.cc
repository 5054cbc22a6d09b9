#include "engine/trigger_schedule.h"

#include <algorithm>
#include <type_traits>

namespace gaitproof {

void TriggerSchedule::Start(const Campaign& c, FaultSource& source, const std::vector<bool>& present,
                            Scenario& realised) {
  source_ = &source;
  realised_ = &realised;
  dt_s_ = c.controller.period_s;
  duration_s_ = c.duration_s;
  nominal_step_s_ = c.robot.spec.gait.step_time_s;
  triggers_.clear();
  pending_.clear();
  step_bound_.clear();
  active_.clear();
  records_.clear();
  evidence_.assign(c.faults.size(), PushEvidence{});
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const FaultSpec& f = c.faults[i];
    if (!present[i] || !f.IsPush()) continue;
    Trigger tr{i, Form::kTimed, &f.trigger, true, 0.0};
    tr.next_time_s = f.trigger.Start();
    std::visit(
        [&](const auto& form) {
          using F = std::decay_t<decltype(form)>;
          if constexpr (std::is_same_v<F, TriggerSpec::OnGaitState>) tr.form = Form::kGaitState;
          if constexpr (std::is_same_v<F, TriggerSpec::EveryStep>) tr.form = Form::kEveryStep;
          if constexpr (std::is_same_v<F, TriggerSpec::EveryGaitCycle>) tr.form = Form::kEveryGaitCycle;
          if constexpr (std::is_same_v<F, TriggerSpec::EveryPeriod>) {
            tr.once = false;
            tr.period_s = form.period_s;
          }
        },
        f.trigger.Form());
    triggers_.push_back(tr);
    for (PushOccurrence& o : source.IndependentPushes(i)) {
      realised.faults[i].pushes.push_back(o);
      if (o.start.kind == PushStart::Kind::kAtTime) {
        pending_.push_back({i, o.start.t_s, o.values});
      } else {
        step_bound_.push_back({i, o.start.step, o.start.phase, o.values});
      }
    }
  }
}

void TriggerSchedule::Tick(double t, const Feedback& fb, bool exchanged, const Truth& truth,
                           const ControllerStep& step, Plant& plant) {
  for (Trigger& tr : triggers_)
    if (!tr.done) TickTrigger(tr, t, fb, exchanged, truth, step, plant);

  // Occurrences with a start of their own (explicit scenarios only).
  for (std::size_t j = 0; j < step_bound_.size();) {
    if (fb.step_count >= step_bound_[j].step) {
      const double t_ex = step.StepStart(truth);
      pending_.push_back({step_bound_[j].fault, std::max(t, t_ex + step_bound_[j].phase * nominal_step_s_),
                          step_bound_[j].values});
      step_bound_.erase(step_bound_.begin() + static_cast<std::ptrdiff_t>(j));
    } else {
      ++j;
    }
  }
  for (std::size_t j = 0; j < pending_.size();) {
    if (pending_[j].t_start_s < t + dt_s_) {
      Fire(pending_[j].fault, std::max(pending_[j].t_start_s, t), pending_[j].values, truth, t, step, plant);
      pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(j));
    } else {
      ++j;
    }
  }
}

void TriggerSchedule::TickTrigger(Trigger& tr, double t, const Feedback& fb, bool exchanged, const Truth& truth,
                                  const ControllerStep& step, Plant& plant) {
  const TriggerSpec& ts = *tr.spec;
  switch (tr.form) {
    case Form::kGaitState: {
      const bool open = t + 0.5 * dt_s_ >= ts.from_s && t < ts.until_s && ts.gait.Holds(truth, nominal_step_s_);
      if (open && !tr.gate_was_open) Fires(tr, t, truth, t, step, plant);
      tr.gate_was_open = open;
      return;
    }
    case Form::kEveryStep:
    case Form::kEveryGaitCycle: {
      if (!exchanged) return;
      // The controller's exchange: its time (StepStart) and the side it exchanged onto, so
      // that a gait cycle starts at the same gait event on every plant.
      const double t_ex = step.StepStart(truth);
      if (t_ex >= ts.until_s) {
        tr.done = true;
        return;
      }
      // Half a period of slack: an exchange computed at 4.7999999 belongs to from_s = 4.8.
      if (t_ex + 0.5 * dt_s_ < ts.from_s) return;
      if (tr.form == Form::kEveryGaitCycle && fb.support != Side::kRight) return;
      Fires(tr, t, truth, t, step, plant);
      return;
    }
    case Form::kTimed:
      // at_s and period: fire at the exact time if it falls inside this tick.
      if (tr.next_time_s >= ts.until_s || tr.next_time_s >= duration_s_) {
        tr.done = true;
        return;
      }
      if (tr.next_time_s < t + dt_s_) {
        Fires(tr, std::max(tr.next_time_s, t), truth, t, step, plant);
        if (tr.once) {
          tr.done = true;
        } else {
          tr.next_time_s += tr.period_s;
        }
      }
      return;
  }
}

void TriggerSchedule::Fires(Trigger& tr, double t_fire, const Truth& truth, double t_now, const ControllerStep& step,
                            Plant& plant) {
  // Its next occurrence pushes now, later in the step (a phase start), or not at all (an
  // explicit scenario with no occurrence left).
  const std::int64_t k = tr.occurrences++;
  std::optional<PushOccurrence> o = source_->TriggeredPush(tr.fault, k);
  if (!o) return;
  realised_->faults[tr.fault].pushes.push_back(*o);
  double t_start = t_fire;
  if (o->start.kind == PushStart::Kind::kPhase)
    t_start = std::max(t_fire, step.StepStart(truth) + o->start.phase * nominal_step_s_);
  if (t_start < t_now + dt_s_) {
    Fire(tr.fault, t_start, o->values, truth, t_now, step, plant);
  } else {
    pending_.push_back({tr.fault, t_start, o->values});
  }
}

void TriggerSchedule::Fire(std::size_t fault, double t_start, const PushValues& values, const Truth& truth,
                           double t_now, const ControllerStep& step, Plant& plant) {
  for (const Push& piece : PushPieces(values, t_start)) {
    plant.AddPush(piece);
    active_.push_back({piece.t_start_s, piece.t_start_s + piece.duration_s, piece.force_W});
  }
  PushEvidence& ev = evidence_[fault];
  if (!ev.t_first_s) ev.t_first_s = t_start;
  ev.max_force_N = std::max(ev.max_force_N, values.force_W.norm());
  // The gait event the push meets is the controller's: its support side, its step count and
  // the time since its exchange. While the plant agrees with the controller on the step (the
  // LIPM, exactly) this is the plant's own exchange; while the plant's exchange lags behind
  // the controller's (a multibody plant's contact), the plant's side and step are recorded
  // beside it.
  FiredPush r;
  r.fault = fault;
  r.t_s = t_start;
  r.values = values;
  r.impulse_Ns = PushImpulse(values);
  r.support = step.support();
  r.step = step.step();
  r.plant_agrees = truth.step_count == step.step() && truth.support == step.support();
  const double t_in_step =
      r.plant_agrees ? truth.t_since_exchange_s + (t_start - t_now) : t_start - step.StepStart(truth);
  r.phase = t_in_step / nominal_step_s_;
  r.plant_support = truth.support;
  r.plant_step = truth.step_count;
  records_.push_back(std::move(r));
}

}  // namespace gaitproof
