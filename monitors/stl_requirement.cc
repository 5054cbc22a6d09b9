#include "monitors/stl_requirement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace gaitproof {

stl::Formula CompileRequirementFormula(const Requirement& r, const std::map<std::string, double>& constants,
                                       double period_s) {
  try {
    stl::Formula f = stl::Parse(r.stl, StlSignals(), constants);
    stl::Discretise(f, period_s);
    stl::OnlineEvaluator check(f);  // refuses an unbounded future operator
    return f;
  } catch (const InputError& e) {
    throw InputError("requirement '" + r.id + "': " + e.what());
  }
}

void CheckFormulaSyntax(const ConfigNode& set_node, const RequirementSet& set) {
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (r.stl.empty()) continue;
    try {
      stl::Parse(r.stl, StlSignals(), set.constants.values);
    } catch (const InputError& e) {
      set_node.Child("requirements").Element(i).Child("stl").Fail("requirement '" + r.id + "': " + e.what());
    }
  }
}

void CheckFormulaBounds(const RequirementSet& set, double period_s, const std::string& origin) {
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (r.stl.empty()) continue;
    try {
      CompileRequirementFormula(r, set.constants.values, period_s);
    } catch (const InputError& e) {
      std::ostringstream os;
      os.precision(10);
      os << origin << ": key 'requirements[" << i << "].stl': " << e.what() << " (controller.period_s = " << period_s
         << " s)";
      throw InputError(os.str());
    }
  }
}

SampleTimes::SampleTimes(std::size_t keep) {
  std::size_t size = 1;
  while (size < keep) size <<= 1;
  t_.assign(size, 0.0);
  mask_ = size - 1;
}

void SampleTimes::Reset() {
  std::fill(t_.begin(), t_.end(), 0.0);
  n_ = 0;
}

StlRequirementMonitor::StlRequirementMonitor(const Requirement& requirement,
                                             const std::map<std::string, double>& constants,
                                             const RobotSpec& spec, double period_s,
                                             std::shared_ptr<StlSignalHub> hub)
    : StlRequirementMonitor(requirement, CompileRequirementFormula(requirement, constants, period_s),
                            std::move(hub)) {
  if (!hub_) hub_ = std::make_shared<StlSignalHub>(spec, formula_.signals_used);
}

StlRequirementMonitor::StlRequirementMonitor(const Requirement& requirement, const stl::Formula& formula,
                                             std::shared_ptr<StlSignalHub> hub)
    : id_(requirement.id),
      text_(requirement.stl),
      char_scale_(requirement.char_scale),
      formula_(formula),
      eval_(std::make_unique<stl::OnlineEvaluator>(formula_)),
      hub_(std::move(hub)),
      over_body_(formula_.VerdictBody() >= 0),
      own_times_(static_cast<std::size_t>(eval_->Delay() + 1)),
      times_(&own_times_) {
  unit_ = stl::UnitOf(formula_, StlSignals());
  std::ostringstream os;
  os << "stl{" << text_ << "} delay_ticks=" << eval_->Delay();
  reason_ = os.str();
}

StlRequirementMonitor::~StlRequirementMonitor() = default;

void StlRequirementMonitor::OnMargin(void* self, std::int64_t index, double value) {
  auto* m = static_cast<StlRequirementMonitor*>(self);
  // Without an outermost always the requirement is the robustness at the first sample only.
  if (!m->over_body_ && index > 0) return;
  // While observing, the output is the oldest sample in the ring, in the slot written next.
  m->tracker_.Observe(m->times_->At(index), value, m->dt_s_);
  if (m->finish_sink_) m->finish_sink_(m->finish_context_, index, value);
}

void StlRequirementMonitor::Observe(const Truth& truth, const StepCommand& command, double dt_s) {
  if (finished_) return;
  own_times_.Push(truth.t_s);
  ObserveValues(hub_->Sample(truth, command, dt_s), dt_s);
}

void StlRequirementMonitor::Reset() {
  eval_->Reset();
  own_times_.Reset();
  dt_s_ = 0.0;
  tracker_ = MarginTracker();
  finished_ = false;
  finish_sink_ = nullptr;
  finish_context_ = nullptr;
}

void StlRequirementMonitor::Finish(MarginSink sink, void* context) {
  if (finished_) return;
  finished_ = true;
  finish_sink_ = sink;
  finish_context_ = context;
  eval_->Close(&OnMargin, this);
  finish_sink_ = nullptr;
  finish_context_ = nullptr;
}

Verdict StlRequirementMonitor::GetVerdict() const {
  Verdict v;
  v.requirement_id = id_;
  v.monitor = "stl";
  v.unit = unit_;
  v.char_scale = char_scale_;
  v.reason = reason_;
  if (!finished_) v.reason += " (not finished)";
  if (tracker_.samples() == 0) v.reason += "; no defined samples";
  tracker_.FillVerdict(&v);
  return v;
}

StlRequirementGroup::StlRequirementGroup(const RequirementSet& set, const RobotSpec& spec,
                                         const std::vector<stl::Formula>& formulas, const std::vector<int>& used,
                                         const std::vector<std::pair<int, std::size_t>>& provided)
    : monitors_(set.requirements.size()),
      provided_index_(provided),
      provided_(provided.size(), {-1, nullptr}),
      sampler_(spec, used, [&] {
        // Placeholders until Start names the episode's monitors.
        std::vector<std::pair<int, const Monitor*>> p;
        for (const auto& [s, i] : provided) p.emplace_back(s, nullptr);
        return p;
      }()) {
  std::size_t keep = 1;
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    const Requirement& r = set.requirements[i];
    if (r.stl.empty()) continue;
    monitors_[i] = std::make_unique<StlRequirementMonitor>(r, formulas[i], nullptr);
    keep = std::max(keep, static_cast<std::size_t>(monitors_[i]->MarginDelayTicks() + 1));
    active_.push_back(monitors_[i].get());
  }
  times_ = SampleTimes(keep);
  for (StlRequirementMonitor* m : active_) {
    m->UseTimes(&times_);
    steady_entries_.push_back({m->eval_.get(), &m->tracker_, m->eval_->Delay() + 1});
  }
}

StlRequirementGroup::~StlRequirementGroup() = default;

void StlRequirementGroup::Start(const std::vector<std::unique_ptr<Monitor>>& monitors) {
  for (std::size_t k = 0; k < provided_index_.size(); ++k)
    provided_[k] = {provided_index_[k].first, monitors[provided_index_[k].second].get()};
  sampler_.Restart(provided_);
  times_.Reset();
  steady_ = false;
  for (StlRequirementMonitor* m : active_) m->Reset();
}

}  // namespace gaitproof
