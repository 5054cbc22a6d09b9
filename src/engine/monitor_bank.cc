#include "engine/monitor_bank.h"

#include <limits>

#include "engine/trace_recorder.h"
#include "monitors/registry.h"
#include "monitors/stl_requirement.h"

namespace gaitproof {

MonitorBank::MonitorBank(const RequirementSet& set, const RobotSpec& spec, double dt_s)
    : set_(set), spec_(spec), compiled_(std::make_unique<CompiledRequirementSet>(CompileRequirementSet(set, dt_s))) {}

MonitorBank::~MonitorBank() = default;

void MonitorBank::Start() {
  owned_.clear();
  owned_.resize(set_.requirements.size());
  bool any_formula = false;
  for (std::size_t i = 0; i < owned_.size(); ++i) {
    if (set_.requirements[i].stl.empty()) {
      owned_[i] = MakeMonitor(set_.requirements[i], spec_);
    } else {
      any_formula = true;
    }
  }
  if (any_formula) {
    if (!formulas_)
      formulas_ = std::make_unique<StlRequirementGroup>(set_, spec_, compiled_->formulas, compiled_->used,
                                                        compiled_->provided);
    formulas_->Start(owned_);
  }
  monitors_.assign(owned_.size(), nullptr);
  observe_order_.clear();
  for (std::size_t i = 0; i < owned_.size(); ++i) {
    monitors_[i] = owned_[i] ? owned_[i].get() : formulas_->monitor(i);
    if (owned_[i]) observe_order_.push_back(owned_[i].get());
  }
}

bool MonitorBank::Observe(const Truth& truth, const StepCommand& cmd, double dt_s) {
  bool terminal = false;
  for (Monitor* m : observe_order_) {
    m->Observe(truth, cmd, dt_s);
    terminal = terminal || m->Terminal();
  }
  if (formulas_) formulas_->Observe(truth, cmd, dt_s);  // never terminal
  return terminal;
}

void MonitorBank::RecordMargins(TraceRecorder& trace, std::int64_t tick) const {
  for (std::size_t i = 0; i < monitors_.size(); ++i) {
    const Monitor& m = *monitors_[i];
    // A delayed margin belongs to an earlier tick's row.
    const std::int64_t delay = m.MarginDelayTicks();
    trace.AddMargin(delay == 0 ? m.LastMargin() : std::numeric_limits<double>::quiet_NaN());
    if (delay > 0 && tick >= delay) trace.SetMargin(tick - delay, i, m.LastMargin());
  }
}

void MonitorBank::Finish(TraceRecorder& trace) {
  struct Sink {
    TraceRecorder* trace;
    std::size_t requirement;
    static void Write(void* self, std::int64_t tick, double margin) {
      auto* s = static_cast<Sink*>(self);
      s->trace->SetMargin(tick, s->requirement, margin);
    }
  };
  for (std::size_t i = 0; i < monitors_.size(); ++i) {
    Sink sink{&trace, i};
    monitors_[i]->Finish(&Sink::Write, &sink);
  }
}

}  // namespace gaitproof
