// The public API (include/gaitproof/gaitproof.h) over the engine's scenario session
// (engine/session.h): each API type converted from and to the engine's own here, and the
// engine's errors rethrown as the API's.
#include "gaitproof/gaitproof.h"

#include <utility>

#include "core/error.h"
#include "engine/session.h"

namespace gaitproof::api {

namespace {

namespace eng = ::gaitproof;

/// Runs `f`, rethrowing the engine's errors as the API's (the message kept).
template <class F>
auto Translated(F f) -> decltype(f()) {
  try {
    return f();
  } catch (const eng::InputError& e) {
    throw InputError(e.what());
  } catch (const eng::RuntimeFailure& e) {
    throw RuntimeFailure(e.what());
  }
}

const char* ProfileName(PushProfile p) { return p == PushProfile::kHalfSine ? "half_sine" : "rect"; }

PushProfile ProfileOf(const std::string& name) {
  return name == "half_sine" ? PushProfile::kHalfSine : PushProfile::kRectangular;
}

eng::PushStart::Kind StartKindOf(PushTiming t) {
  switch (t) {
    case PushTiming::kAtPhase: return eng::PushStart::Kind::kPhase;
    case PushTiming::kAtTime: return eng::PushStart::Kind::kAtTime;
    case PushTiming::kAtStepPhase: return eng::PushStart::Kind::kStepPhase;
    case PushTiming::kAtTrigger: break;
  }
  return eng::PushStart::Kind::kTrigger;
}

PushTiming TimingOf(eng::PushStart::Kind k) {
  switch (k) {
    case eng::PushStart::Kind::kPhase: return PushTiming::kAtPhase;
    case eng::PushStart::Kind::kAtTime: return PushTiming::kAtTime;
    case eng::PushStart::Kind::kStepPhase: return PushTiming::kAtStepPhase;
    case eng::PushStart::Kind::kTrigger: break;
  }
  return PushTiming::kAtTrigger;
}

eng::Scenario ToEngine(const Scenario& s) {
  eng::Scenario out;
  out.noise = {s.noise_seed, s.noise_index};
  for (const FaultDraw& d : s.faults) {
    eng::FaultDraw e;
    e.present = d.present;
    e.value = d.value;
    for (const PushOccurrence& p : d.pushes) {
      eng::PushOccurrence o;
      o.values.force_W = eng::Vec3(p.force_N.x, p.force_N.y, p.force_N.z);
      o.values.duration_s = p.duration_s;
      o.values.profile = ProfileName(p.profile);
      o.start.kind = StartKindOf(p.timing);
      o.start.t_s = p.t_s;
      o.start.phase = p.phase;
      o.start.step = p.step;
      e.pushes.push_back(o);
    }
    out.faults.push_back(std::move(e));
  }
  return out;
}

Scenario FromEngine(const eng::Scenario& s) {
  Scenario out;
  out.noise_seed = s.noise.seed;
  out.noise_index = s.noise.index;
  for (const eng::FaultDraw& d : s.faults) {
    FaultDraw a;
    a.present = d.present;
    a.value = d.value;
    for (const eng::PushOccurrence& o : d.pushes) {
      PushOccurrence p;
      p.force_N = {o.values.force_W.x(), o.values.force_W.y(), o.values.force_W.z()};
      p.duration_s = o.values.duration_s;
      p.profile = ProfileOf(o.values.profile);
      p.timing = TimingOf(o.start.kind);
      p.t_s = o.start.t_s;
      p.phase = o.start.phase;
      p.step = o.start.step;
      a.pushes.push_back(p);
    }
    out.faults.push_back(std::move(a));
  }
  return out;
}

Distribution DistributionOf(const std::string& name) {
  if (name == "uniform") return Distribution::kUniform;
  if (name == "normal") return Distribution::kNormal;
  if (name == "choice") return Distribution::kChoice;
  return Distribution::kFixed;
}

FaultBox FromEngine(const eng::FaultBox& b) {
  FaultBox out;
  out.fault = b.fault;
  out.channel = b.channel;
  out.optional = b.optional;
  out.push = b.push;
  out.push_form = !b.push ? PushForm::kNotAPush : b.push_form == "polar" ? PushForm::kPolar : PushForm::kCartesian;
  for (const eng::ParameterRange& r : b.ranges) {
    Range a;
    a.key = r.key;
    a.unit = r.unit;
    a.lo = r.lo;
    a.hi = r.hi;
    a.choices = r.choices;
    a.distribution = DistributionOf(r.distribution);
    out.ranges.push_back(std::move(a));
  }
  return out;
}

EpisodeStatus StatusOf(eng::EpisodeStatus status) {
  switch (status) {
    case eng::EpisodeStatus::kOk: return EpisodeStatus::kOk;
    case eng::EpisodeStatus::kSolverFailure: return EpisodeStatus::kSolverFailure;
    case eng::EpisodeStatus::kTimeout: return EpisodeStatus::kTimeout;
    case eng::EpisodeStatus::kCrash: return EpisodeStatus::kCrash;
  }
  return EpisodeStatus::kOk;
}

EpisodeOutcome FromEngine(const eng::EpisodeResult& r) {
  EpisodeOutcome out;
  out.index = r.index;
  out.fell = r.fell;
  out.t_fall_s = r.t_fall_s;
  out.fall_reason = r.fall_reason;
  out.status = StatusOf(r.status);
  out.steps = r.steps;
  out.sim_time_s = r.sim_time_s;
  for (const eng::Verdict& v : r.verdicts) {
    Verdict a;
    a.requirement_id = v.requirement_id;
    a.passed = v.passed;
    a.worst_margin = v.worst_margin;
    a.unit = v.unit;
    a.t_worst_s = v.t_worst_s;
    a.first_violation_s = v.first_violation_s;
    a.violation_duration_s = v.violation_duration_s;
    a.reason = v.reason;
    out.verdicts.push_back(std::move(a));
  }
  return out;
}

std::vector<EpisodeOutcome> FromEngine(const std::vector<eng::EpisodeResult>& results) {
  std::vector<EpisodeOutcome> out;
  out.reserve(results.size());
  for (const eng::EpisodeResult& r : results) out.push_back(FromEngine(r));
  return out;
}

PushOccurrence Push(PushTiming timing, Vec3 force_N, double duration_s, PushProfile profile) {
  PushOccurrence p;
  p.force_N = force_N;
  p.duration_s = duration_s;
  p.profile = profile;
  p.timing = timing;
  return p;
}

}  // namespace

PushOccurrence PushOccurrence::AtTrigger(Vec3 force_N, double duration_s, PushProfile profile) {
  return Push(PushTiming::kAtTrigger, force_N, duration_s, profile);
}

PushOccurrence PushOccurrence::AtPhase(double phase, Vec3 force_N, double duration_s, PushProfile profile) {
  PushOccurrence p = Push(PushTiming::kAtPhase, force_N, duration_s, profile);
  p.phase = phase;
  return p;
}

PushOccurrence PushOccurrence::AtTime(double t_s, Vec3 force_N, double duration_s, PushProfile profile) {
  PushOccurrence p = Push(PushTiming::kAtTime, force_N, duration_s, profile);
  p.t_s = t_s;
  return p;
}

PushOccurrence PushOccurrence::AtStepPhase(std::int64_t step, double phase, Vec3 force_N, double duration_s,
                                           PushProfile profile) {
  PushOccurrence p = Push(PushTiming::kAtStepPhase, force_N, duration_s, profile);
  p.step = step;
  p.phase = phase;
  return p;
}

const Verdict* EpisodeOutcome::Find(const std::string& id) const {
  for (const Verdict& v : verdicts)
    if (v.requirement_id == id) return &v;
  return nullptr;
}

struct Session::Impl {
  eng::ScenarioSession session;
};

Session::Session(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

Session Session::Load(const std::string& campaign_file, const SessionOptions& options) {
  return Translated([&] {
    eng::ScenarioSessionOptions o;
    o.threads = options.threads;
    o.db_path = options.db_path;
    o.kind = options.label;
    o.resume = options.resume;
    return Session(std::make_unique<Impl>(Impl{eng::ScenarioSession::Load(campaign_file, o)}));
  });
}

std::string Session::CampaignName() const { return impl_->session.campaign().name; }

std::vector<FaultBox> Session::Box() const {
  return Translated([&] {
    std::vector<FaultBox> out;
    for (const eng::FaultBox& b : impl_->session.Box()) out.push_back(FromEngine(b));
    return out;
  });
}

Scenario Session::EmptyScenario() const {
  return Translated([&] { return FromEngine(impl_->session.EmptyScenario()); });
}

void Session::Validate(const Scenario& scenario) const {
  Translated([&] { impl_->session.Validate(ToEngine(scenario)); });
}

std::vector<EpisodeOutcome> Session::Run(const std::vector<Scenario>& scenarios) {
  return Translated([&] {
    std::vector<eng::Scenario> s;
    s.reserve(scenarios.size());
    for (const Scenario& a : scenarios) s.push_back(ToEngine(a));
    return FromEngine(impl_->session.Run(s));
  });
}

std::vector<EpisodeOutcome> Session::RunSampled(const std::vector<std::int64_t>& indices) {
  return Translated([&] { return FromEngine(impl_->session.RunSampled(indices)); });
}

std::int64_t Session::ResumedEpisodes() const { return impl_->session.resumed_episodes(); }

}  // namespace gaitproof::api
