// The public API's types from and to the engine's (src/api/convert.h).
#include "api/convert.h"

#include <utility>

#include "core/error.h"

namespace gaitproof::api::detail {

namespace {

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

Distribution DistributionOf(const std::string& name) {
  if (name == "uniform") return Distribution::kUniform;
  if (name == "normal") return Distribution::kNormal;
  if (name == "choice") return Distribution::kChoice;
  return Distribution::kFixed;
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

Verdict FromEngine(const eng::Verdict& v) {
  Verdict a;
  a.requirement_id = v.requirement_id;
  a.passed = v.passed;
  a.worst_margin = v.worst_margin;
  a.unit = v.unit;
  a.t_worst_s = v.t_worst_s;
  a.first_violation_s = v.first_violation_s;
  a.violation_duration_s = v.violation_duration_s;
  a.reason = v.reason;
  a.monitor = v.monitor;
  a.undefined_duration_s = v.undefined_duration_s;
  a.char_scale = v.char_scale;
  a.n_samples = static_cast<std::int64_t>(v.n_samples);
  return a;
}

AppliedPush FromEngine(const eng::PushRecord& p) {
  AppliedPush a;
  a.fault = p.fault;
  a.t_s = p.t_s;
  a.duration_s = p.duration_s;
  a.force_N = {p.force_N[0], p.force_N[1], p.force_N[2]};
  a.impulse_Ns = p.impulse_Ns;
  a.support = p.support;
  a.phase = p.phase;
  a.step = p.step;
  a.plant_support = p.plant_support;
  a.plant_step = p.plant_step;
  a.profile = p.profile;
  return a;
}

FaultEffect FromEngine(const eng::FaultRecord& f) {
  FaultEffect a;
  a.fault = f.fault;
  a.channel = f.channel;
  a.type = f.type;
  a.present = f.present;
  a.value = f.value;
  a.t_open_s = f.t_open_s;
  a.t_active_s = f.t_active_s;
  a.max_abs_effect = f.max_abs_effect;
  return a;
}

EpisodeFigures FromEngine(const eng::EpisodeFigures& f) {
  EpisodeFigures a;
  a.measured = f.measured;
  a.mean_step_time_s = f.mean_step_time_s;
  a.com_displacement_x_W_m = f.com_displacement_W_m[0];
  a.com_displacement_y_W_m = f.com_displacement_W_m[1];
  a.mean_speed_mps = f.mean_speed_mps;
  a.heading_change_rad = f.heading_change_rad;
  a.integrator_steps = f.integrator_steps;
  a.rhs_evaluations = f.rhs_evaluations;
  a.error = f.error;
  return a;
}

}  // namespace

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

EpisodeOutcome FromEngine(const eng::EpisodeResult& r, const std::string& where) {
  EpisodeOutcome out;
  out.index = r.index;
  out.seed = r.seed;
  out.fell = r.fell;
  out.t_fall_s = r.t_fall_s;
  out.fall_reason = r.fall_reason;
  out.status = StatusOf(r.status);
  out.steps = r.steps;
  out.sim_time_s = r.sim_time_s;
  out.terminated_early = r.terminated_early;
  out.verdicts.reserve(r.verdicts.size());
  for (const eng::Verdict& v : r.verdicts) out.verdicts.push_back(FromEngine(v));
  out.drawn = r.params.drawn;
  for (const eng::PushRecord& p : r.params.pushes) out.pushes.push_back(FromEngine(p));
  for (const eng::FaultRecord& f : r.params.faults) out.faults.push_back(FromEngine(f));
  if (r.params.sweep) {
    SweepPlace s;
    s.point = r.params.sweep->point;
    s.episode = r.params.sweep->episode;
    for (const auto& [name, v] : r.params.sweep->values) s.values.emplace_back(name, v);
    out.sweep = std::move(s);
  }
  out.figures = FromEngine(r.figures);
  if (r.origin) {
    EpisodeOrigin o;
    o.kind = r.origin->kind;
    o.index = r.origin->index;
    o.fields_json = r.origin->fields.is_object() ? r.origin->fields.dump() : std::string("{}");
    out.origin = std::move(o);
  }
  if (!r.scenario.is_null()) out.scenario = FromEngine(eng::ScenarioFromJson(r.scenario, where + ": scenario"));
  return out;
}

std::vector<EpisodeOutcome> FromEngine(const std::vector<eng::EpisodeResult>& results) {
  std::vector<EpisodeOutcome> out;
  out.reserve(results.size());
  for (const eng::EpisodeResult& r : results)
    out.push_back(FromEngine(r, "episode " + std::to_string(r.index)));
  return out;
}

Trace FromEngine(const eng::Trace& t) {
  Trace out;
  out.columns = t.columns;
  out.values.assign(t.columns.size(), std::vector<double>(t.rows.size()));
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    for (std::size_t c = 0; c < t.columns.size() && c < t.rows[k].size(); ++c) out.values[c][k] = t.rows[k][c];
  return out;
}

eng::Trace ToEngine(const Trace& t) {
  if (t.values.size() != t.columns.size())
    throw InputError("trace: " + std::to_string(t.columns.size()) + " column names for " +
                     std::to_string(t.values.size()) + " columns of values");
  eng::Trace out;
  out.columns = t.columns;
  const std::size_t n = t.values.empty() ? 0 : t.values[0].size();
  for (std::size_t c = 0; c < t.values.size(); ++c)
    if (t.values[c].size() != n)
      throw InputError("trace: column '" + t.columns[c] + "' holds " + std::to_string(t.values[c].size()) +
                       " values, expected " + std::to_string(n) + " (as many as column '" + t.columns[0] + "')");
  out.rows.assign(n, std::vector<double>(t.columns.size()));
  for (std::size_t c = 0; c < t.values.size(); ++c)
    for (std::size_t k = 0; k < n; ++k) out.rows[k][c] = t.values[c][k];
  return out;
}

}  // namespace gaitproof::api::detail
