#include "engine/episode.h"

#include <chrono>
#include <cmath>
#include <exception>

#include <limits>
#include <optional>

#include "engine/fault_signal.h"
#include "engine/faults.h"
#include "engine/scenario.h"
#include "engine/plants.h"
#include "store/record_codec.h"
#include "monitors/registry.h"
#include "monitors/stl_requirement.h"
#include "monitors/stl_signals.h"

namespace gaitproof {

const std::vector<std::string>& TraceColumns() {
  static const std::vector<std::string> kColumns = {
      "t", "lambda", "t_step", "T_nominal_remaining", "est_cx", "est_vx", "est_cy", "est_vy",
      "y_offset", "dT", "L_y", "x_offset", "L_x", "true_cx", "true_vx", "true_cy", "true_vy",
      "zmp_x", "zmp_y", "cp_x", "cp_y", "step_count", "foot_x_W", "foot_y_W", "foot_yaw_W",
      "com_x_W", "com_y_W", "zmp_x_W", "zmp_y_W", "cp_x_W", "cp_y_W", "push_x_N", "push_y_N",
      "push_z_N"};
  return kColumns;
}

std::string MarginColumn(const std::string& requirement_id) { return "margin_" + requirement_id; }

const std::vector<stl::Signal>& FormulaSignals() { return StlSignals(); }

nlohmann::json SampledOrigin(std::int64_t index) { return {{"kind", "sampled"}, {"index", index}}; }

EpisodeRunner::EpisodeRunner(const Campaign& campaign)
    : campaign_(campaign), plant_(MakePlant(campaign)) {}

EpisodeRunner::~EpisodeRunner() = default;

namespace {

/// Runtime state of one fault's trigger.
struct TriggerState {
  std::int64_t occurrences{0};
  double next_time_s{0.0};   // for at_s / period triggers
  bool done{false};
  bool gate_was_open{false}; // for gait-state push triggers (fire on entry)
};

/// Evidence of a push fault: its first start and its largest force.
struct PushEvidence {
  std::optional<double> t_first_s;
  double max_force_N{0.0};
};

/// Which seam signal an engine-channel fault transforms.
enum class Seam { kFeedbackCom, kCommandZmp, kCommandStep };

Seam SeamOf(const std::string& channel) {
  if (channel == "feedback.com") return Seam::kFeedbackCom;
  if (channel == "command.zmp") return Seam::kCommandZmp;
  return Seam::kCommandStep;
}

/// The gait-state part of a trigger (step, support, phase) at the state `tr`.
bool GaitConditionHolds(const TriggerSpec& ts, const Truth& tr, double nominal_step_s) {
  if (ts.step && tr.step_count != *ts.step) return false;
  if (ts.support != "any") {
    const bool both = tr.feet[0].in_contact && tr.feet[1].in_contact;
    if (ts.support == "single" && both) return false;
    if (ts.support == "double" && !both) return false;
    if (ts.support == "left" && tr.support != Side::kLeft) return false;
    if (ts.support == "right" && tr.support != Side::kRight) return false;
  }
  if (!ts.phase.empty()) {
    const double phase = tr.t_since_exchange_s / nominal_step_s;
    if (phase < ts.phase[0] || phase >= ts.phase[1]) return false;
  }
  return true;
}

bool IsFinite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// An occurrence to fire when its start time comes.
struct PendingPush {
  std::size_t fault;
  double t_start_s;
  PushValues values;
};

/// An occurrence to start at a phase of step `step` (its start is known once the step begins).
struct StepBoundPush {
  std::size_t fault;
  std::int64_t step;
  double phase;
  PushValues values;
};

/// A push in effect, for the trace's push columns.
struct ActivePush {
  double t0, t1;
  Vec3 force_W;
};

}  // namespace

EpisodeResult EpisodeRunner::Run(std::int64_t index, Trace* trace) {
  EpisodeRequest request;
  request.index = index;
  return Run(request, trace);
}

EpisodeResult EpisodeRunner::Run(const EpisodeRequest& request, Trace* trace) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Campaign& c = campaign_;
  const RobotSpec& spec = c.robot.spec;
  const double dt = c.controller.period_s;
  const double nominal_step_s = spec.gait.step_time_s;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(c.duration_s / dt));
  const std::int64_t index = request.index;

  // Every value the episode would draw comes from the source: the campaign's streams for a
  // sampled episode, the caller's values for an explicit one.
  std::optional<SampledFaults> sampled;
  std::optional<ExplicitFaults> chosen;
  if (request.scenario) {
    chosen.emplace(c, *request.scenario);
  } else {
    sampled.emplace(c, index);
  }
  FaultSource& source = chosen ? static_cast<FaultSource&>(*chosen) : static_cast<FaultSource&>(*sampled);
  const NoiseKey noise = source.Noise();

  EpisodeResult result;
  result.index = index;
  result.seed = c.seed;
  result.origin = request.origin.is_null() ? EpisodeOrigin::Sampled(index)
                                           : OriginFromJson(request.origin, "episode request: origin");
  std::vector<PushRecord> pushes;
  Scenario realised;  // what the source served, in the order it was asked
  realised.noise = noise;

  std::unique_ptr<Controller> controller = MakeController(c.controller, spec);
  if (!compiled_) compiled_ = std::make_unique<CompiledRequirementSet>(CompileRequirementSet(c.requirements.set, dt));
  // The monitor kinds are made for each episode; the formulas' monitors are the runner's, made
  // at its first Run and reset here.
  std::vector<std::unique_ptr<Monitor>> owned(c.requirements.set.requirements.size());
  for (std::size_t i = 0; i < owned.size(); ++i)
    if (c.requirements.set.requirements[i].stl.empty()) owned[i] = MakeMonitor(c.requirements.set.requirements[i], spec);
  bool any_formula = false;
  for (const Requirement& r : c.requirements.set.requirements) any_formula = any_formula || !r.stl.empty();
  if (any_formula) {
    if (!formulas_)
      formulas_ = std::make_unique<StlRequirementGroup>(c.requirements.set, spec, compiled_->formulas, compiled_->used,
                                                        compiled_->provided);
    formulas_->Start(owned);
  }
  StlRequirementGroup* const formulas = any_formula ? formulas_.get() : nullptr;
  std::vector<Monitor*> monitors(owned.size());
  for (std::size_t i = 0; i < owned.size(); ++i) monitors[i] = owned[i] ? owned[i].get() : formulas->monitor(i);

  const VelocityCommand v0 = c.CommandAt(0.0);
  const InitialState init = controller->NominalStart(v0);
  plant_->Reset(init, RandomStream(noise.seed, noise.index, "plant"));

  // Per-episode fault state: built here, dropped at the end, never shared between episodes.
  const std::size_t n_faults = c.faults.size();
  realised.faults.resize(n_faults);
  std::vector<TriggerState> triggers(n_faults);
  std::vector<bool> present(n_faults, false);
  std::vector<PushEvidence> push_evidence(n_faults);
  std::vector<std::optional<FaultSignal>> signals(n_faults);
  std::vector<Seam> seams(n_faults, Seam::kFeedbackCom);
  std::vector<std::optional<ChannelFault>> plant_faults(n_faults);
  std::vector<std::size_t> plant_slot(n_faults, 0);
  std::vector<PendingPush> pending;      // occurrences whose start lies ahead
  std::vector<StepBoundPush> step_bound;  // occurrences waiting for their step to begin
  std::size_t plant_fault_count = 0;
  bool any_seam[3] = {false, false, false};
  for (std::size_t i = 0; i < n_faults; ++i) {
    const FaultSpec& f = c.faults[i];
    const TriggerSpec& t = f.trigger;
    triggers[i].next_time_s = t.at_s ? *t.at_s : t.from_s;
    present[i] = source.Present(i);
    realised.faults[i].present = present[i];
    if (!present[i]) continue;
    if (f.IsPush()) {
      for (PushOccurrence& o : source.IndependentPushes(i)) {
        realised.faults[i].pushes.push_back(o);
        if (o.start.kind == PushStart::Kind::kAtTime) {
          pending.push_back({i, o.start.t_s, o.values});
        } else {
          step_bound.push_back({i, o.start.step, o.start.phase, o.values});
        }
      }
      continue;
    }
    if (const EngineChannel* ch = FindEngineChannel(f.channel)) {
      std::vector<double> value = source.ChannelValues(i, ch->dimension);
      realised.faults[i].value = value;
      signals[i].emplace(ChannelFaultFor(c, i, std::move(value)), ch->dimension, i,
                         RandomStream(noise.seed, noise.index, "fault/" + std::to_string(i) + "/noise"));
      seams[i] = SeamOf(f.channel);
      any_seam[static_cast<int>(seams[i])] = true;
    } else {
      // A plant channel: one value per given component.
      std::vector<double> value = source.ChannelValues(i, 1);
      realised.faults[i].value = value;
      plant_faults[i] = ChannelFaultFor(c, i, std::move(value));
      plant_->AddChannelFault(*plant_faults[i]);
      plant_slot[i] = plant_fault_count++;
    }
  }
  // Applies the faults of one seam to the sample x (in place); true if any acted on it.
  auto apply_seam = [&](Seam seam, double t_now, const Truth& tr, double* x) {
    bool acted = false;
    for (std::size_t i = 0; i < n_faults; ++i) {
      if (!signals[i] || seams[i] != seam) continue;
      signals[i]->Apply(t_now, x, GaitConditionHolds(c.faults[i].trigger, tr, nominal_step_s));
      acted = acted || signals[i]->active();
    }
    return acted;
  };
  std::vector<ActivePush> active;
  const double timeout_s = c.episode_timeout_s;
  bool timed_out = false;

  // Counters are differences over this episode: the plant is reused across episodes.
  const PlantCounters counters_start = plant_->Counters();
  Feedback fb = plant_->GetFeedback();
  controller->Reset(fb, v0);
  std::int64_t last_step = fb.step_count;
  std::vector<double> exchange_times;
  const Vec3 com_start = plant_->GetTruth().com_W;

  // A trace also carries every formula signal, sampled as the monitors see it.
  std::unique_ptr<StlSignalSampler> trace_signals;
  const std::size_t margin_base = TraceColumns().size();
  if (trace) {
    trace->columns = TraceColumns();
    for (const Requirement& r : c.requirements.set.requirements) trace->columns.push_back(MarginColumn(r.id));
    for (const stl::Signal& s : StlSignals()) trace->columns.push_back(s.name);
    trace->rows.clear();
    trace_signals = std::make_unique<StlSignalSampler>(spec, std::vector<int>{});
  }
  Truth observed;  // the plant's truth after the tick, with the engine's push flag
  // Formulas read the other monitors' margins of the same tick: they observe last.
  std::vector<Monitor*> observe_order;
  observe_order.reserve(monitors.size());
  for (const auto& m : owned)
    if (m) observe_order.push_back(m.get());

  // When the step the controller is in began: the plant's exchange time while the plant agrees
  // with the controller on the step count (the LIPM, exactly); the tick at which the controller
  // exchanged while the plant's own exchange still lags behind it (a multibody plant's contact
  // detection), so that a phase means the same gait event on every plant.
  std::int64_t fb_step = fb.step_count;
  Side fb_support = fb.support;  // the controller's support side, updated with fb_step
  double fb_exchange_t = 0.0;
  auto StepStart = [&](const Truth& tr) {
    return tr.step_count == fb_step ? tr.t_s - tr.t_since_exchange_s : fb_exchange_t;
  };
  // Schedules one push of fault i starting at t_start (inside the current tick).
  auto fire = [&](std::size_t i, double t_start, const PushValues& values, const Truth& truth_now, double t_now) {
    for (const Push& piece : PushPieces(values, t_start)) {
      plant_->AddPush(piece);
      active.push_back({piece.t_start_s, piece.t_start_s + piece.duration_s, piece.force_W});
    }
    PushEvidence& ev = push_evidence[i];
    if (!ev.t_first_s) ev.t_first_s = t_start;
    ev.max_force_N = std::max(ev.max_force_N, values.force_W.norm());
    // The gait event the push meets is the controller's: its support side, its step count and
    // the time since its exchange. While the plant agrees with the controller on the step (the
    // LIPM, exactly) this is the plant's own exchange; while the plant's exchange lags behind
    // the controller's (a multibody plant's contact), the plant's side and step are recorded
    // beside it.
    const bool plant_agrees = truth_now.step_count == fb_step && truth_now.support == fb_support;
    const double t_in_step = plant_agrees ? truth_now.t_since_exchange_s + (t_start - t_now)
                                          : t_start - StepStart(truth_now);
    PushRecord entry;
    entry.fault = i;
    entry.t_s = t_start;
    entry.duration_s = values.duration_s;
    entry.force_N = {values.force_W.x(), values.force_W.y(), values.force_W.z()};
    entry.impulse_Ns = PushImpulse(values);
    entry.support = SideName(fb_support);
    entry.phase = t_in_step / nominal_step_s;
    entry.step = fb_step;
    if (!plant_agrees) {
      entry.plant_support = SideName(truth_now.support);
      entry.plant_step = truth_now.step_count;
    }
    if (values.profile != "rect") entry.profile = values.profile;
    pushes.push_back(std::move(entry));
  };
  // The trigger of fault i fires at t_fire: its next occurrence pushes now, later in the step
  // (a phase start), or not at all (an explicit scenario with no occurrence left).
  auto trigger_fires = [&](std::size_t i, double t_fire, const Truth& truth_now, double t_now) {
    const std::int64_t k = triggers[i].occurrences++;
    std::optional<PushOccurrence> o = source.TriggeredPush(i, k);
    if (!o) return;
    realised.faults[i].pushes.push_back(*o);
    double t_start = t_fire;
    if (o->start.kind == PushStart::Kind::kPhase)
      t_start = std::max(t_fire, StepStart(truth_now) + o->start.phase * nominal_step_s);
    if (t_start < t_now + dt) {
      fire(i, t_start, o->values, truth_now, t_now);
    } else {
      pending.push_back({i, t_start, o->values});
    }
  };

  bool stopped = false;
  double t = 0.0;
  std::int64_t k = 0;
  std::string error;
  try {
    for (; k < n_ticks; ++k) {
      t = static_cast<double>(k) * dt;
      if (timeout_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() > timeout_s) {
        timed_out = true;
        break;
      }
      const Truth& truth0 = plant_->GetTruth();
      fb = plant_->GetFeedback();

      // Fault triggers, evaluated at the start of each tick.
      const bool exchanged = fb.step_count != last_step;
      if (exchanged) fb_exchange_t = t;
      fb_step = fb.step_count;
      fb_support = fb.support;
      if (exchanged) {
        exchange_times.push_back(truth0.t_s - truth0.t_since_exchange_s);
        last_step = fb.step_count;
      }
      for (std::size_t i = 0; i < c.faults.size(); ++i) {
        const TriggerSpec& ts = c.faults[i].trigger;
        TriggerState& st = triggers[i];
        if (st.done || !present[i] || !c.faults[i].IsPush()) continue;
        if (ts.HasGaitCondition()) {
          const bool open = t + 0.5 * dt >= ts.from_s && t < ts.until_s &&
                            GaitConditionHolds(ts, truth0, nominal_step_s);
          if (open && !st.gate_was_open) trigger_fires(i, t, truth0, t);
          st.gate_was_open = open;
          continue;
        }
        if (ts.every == "step" || ts.every == "gait_cycle") {
          if (!exchanged) continue;
          // The controller's exchange: its time (StepStart) and the side it exchanged onto, so
          // that a gait cycle starts at the same gait event on every plant.
          const double t_ex = StepStart(truth0);
          if (t_ex >= ts.until_s) { st.done = true; continue; }
          // Half a period of slack: an exchange computed at 4.7999999 belongs to from_s = 4.8.
          if (t_ex + 0.5 * dt < ts.from_s) continue;
          if (ts.every == "gait_cycle" && fb.support != Side::kRight) continue;
          trigger_fires(i, t, truth0, t);
        } else {
          // at_s and period: fire at the exact time if it falls inside this tick.
          if (st.next_time_s >= ts.until_s || st.next_time_s >= c.duration_s) { st.done = true; continue; }
          if (st.next_time_s < t + dt) {
            trigger_fires(i, std::max(st.next_time_s, t), truth0, t);
            if (ts.at_s) st.done = true; else st.next_time_s += ts.period_s;
          }
        }
      }

      // Occurrences with a start of their own (explicit scenarios only).
      if (!step_bound.empty()) {
        for (std::size_t j = 0; j < step_bound.size();) {
          if (fb.step_count >= step_bound[j].step) {
            const double t_ex = StepStart(truth0);
            pending.push_back({step_bound[j].fault, std::max(t, t_ex + step_bound[j].phase * nominal_step_s),
                               step_bound[j].values});
            step_bound.erase(step_bound.begin() + static_cast<std::ptrdiff_t>(j));
          } else {
            ++j;
          }
        }
      }
      if (!pending.empty()) {
        for (std::size_t j = 0; j < pending.size();) {
          if (pending[j].t_start_s < t + dt) {
            fire(pending[j].fault, std::max(pending[j].t_start_s, t), pending[j].values, truth0, t);
            pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(j));
          } else {
            ++j;
          }
        }
      }

      // Engine seam channels: what the controller reads, then what it sends.
      if (any_seam[static_cast<int>(Seam::kFeedbackCom)]) {
        const Pose2& foot = truth0.feet[FootIndex(fb.support)].pose;
        const Vec2 c_W = foot.ToWorld(fb.com_A), v_W = foot.DirToWorld(fb.com_vel_A);
        double x[4] = {c_W.x(), c_W.y(), v_W.x(), v_W.y()};
        if (apply_seam(Seam::kFeedbackCom, t, truth0, x)) {
          fb.com_A = foot.ToLocal(Vec2(x[0], x[1]));
          fb.com_vel_A = foot.DirToLocal(Vec2(x[2], x[3]));
        }
      }
      const VelocityCommand v = c.CommandAt(t);
      StepCommand cmd = controller->Update(fb, v);
      if (any_seam[static_cast<int>(Seam::kCommandZmp)]) {
        double x[2] = {cmd.zmp_A.x(), cmd.zmp_A.y()};
        if (apply_seam(Seam::kCommandZmp, t, truth0, x)) cmd.zmp_A = Vec2(x[0], x[1]);
      }
      if (any_seam[static_cast<int>(Seam::kCommandStep)]) {
        double x[3] = {cmd.step_A.x(), cmd.step_A.y(), cmd.step_yaw_rad};
        if (apply_seam(Seam::kCommandStep, t, truth0, x)) {
          cmd.step_A = Vec2(x[0], x[1]);
          cmd.step_yaw_rad = x[2];
        }
      }

      if (trace) {
        const Pose2& foot = truth0.SupportFoot().pose;
        const Vec2 com_W(truth0.com_W.x(), truth0.com_W.y());
        const Vec2 vel_W(truth0.com_vel_W.x(), truth0.com_vel_W.y());
        const Vec2 com_A = foot.ToLocal(com_W);
        const Vec2 vel_A = foot.DirToLocal(vel_W);
        const Vec2 zmp_A = foot.ToLocal(truth0.zmp_W);
        const Vec2 cp_W = truth0.CapturePointW();
        const Vec2 cp_A = foot.ToLocal(cp_W);
        Vec3 push = Vec3::Zero();
        for (const auto& a : active)
          if (t >= a.t0 && t < a.t1) push += a.force_W;
        trace->rows.push_back({t, Lambda(fb.support), cmd.t_step_s, cmd.nominal_remaining_s,
                               fb.com_A.x(), fb.com_vel_A.x(), fb.com_A.y(), fb.com_vel_A.y(),
                               cmd.zmp_A.y(), cmd.time_to_touchdown_s, cmd.step_A.y(),
                               cmd.zmp_A.x(), cmd.step_A.x(), com_A.x(), vel_A.x(), com_A.y(),
                               vel_A.y(), zmp_A.x(), zmp_A.y(), cp_A.x(), cp_A.y(),
                               static_cast<double>(truth0.step_count), foot.p_W.x(),
                               foot.p_W.y(), foot.yaw_rad, com_W.x(), com_W.y(),
                               truth0.zmp_W.x(), truth0.zmp_W.y(), cp_W.x(), cp_W.y(), push.x(),
                               push.y(), push.z()});
      }

      plant_->Advance(cmd, dt);
      const Truth& truth = plant_->GetTruth();
      observed = truth;
      observed.push_active = false;
      for (const auto& a : active) observed.push_active = observed.push_active || (a.t0 < t + dt && a.t1 > t);
      bool terminal = false;
      for (Monitor* m : observe_order) {
        m->Observe(observed, cmd, dt);
        terminal = terminal || m->Terminal();
      }
      if (formulas) formulas->Observe(observed, cmd, dt);  // never terminal
      if (trace) {
        for (std::size_t mi = 0; mi < monitors.size(); ++mi) {
          const Monitor& m = *monitors[mi];
          // A delayed margin belongs to an earlier tick's row.
          const std::int64_t delay = m.MarginDelayTicks();
          trace->rows.back().push_back(delay == 0 ? m.LastMargin() : std::numeric_limits<double>::quiet_NaN());
          if (delay > 0 && k >= delay)
            trace->rows[static_cast<std::size_t>(k - delay)][margin_base + mi] = m.LastMargin();
        }
      }
      if (trace) {
        trace_signals->Observe(observed, cmd, dt);
        trace->rows.back().insert(trace->rows.back().end(), trace_signals->values(),
                                  trace_signals->values() + trace_signals->size());
      }
      if (truth.solver != SolverStatus::kOk) {
        result.status = EpisodeStatus::kSolverFailure;
        error = SolverStatusName(truth.solver);
        stopped = true;
      } else if (!IsFinite(truth.com_W) || !IsFinite(truth.com_vel_W)) {
        // A plant that lets a NaN through without flagging it is caught here.
        result.status = EpisodeStatus::kSolverFailure;
        error = "non-finite plant state";
        stopped = true;
      }
      if (terminal) stopped = true;
      if (stopped) {
        ++k;
        break;
      }
    }
  } catch (const InputError& e) {
    // A plant that refuses what the episode gave it (a value it cannot take) ends this episode
    // only; the campaign goes on, and the row says why.
    result.status = EpisodeStatus::kSolverFailure;
    error = std::string("plant refused input: ") + e.what();
    stopped = true;
  } catch (const std::exception& e) {
    result.status = EpisodeStatus::kSolverFailure;
    error = e.what();
    stopped = true;
  }

  if (timed_out) {
    // Where the budget ran out depends on the machine: keep nothing of the partial run, so the
    // row is the same whenever the episode times out.
    EpisodeResult out;
    out.index = index;
    out.seed = c.seed;
    out.status = EpisodeStatus::kTimeout;
    out.origin = result.origin;
    out.scenario = ScenarioToJson(realised);
    out.figures.error = "wall-clock budget episode_timeout_s = " + std::to_string(timeout_s) + " s exceeded";
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return out;
  }

  // Monitors with a delayed margin emit their last ones (windows cut at the episode's end).
  struct TraceColumn {
    Trace* trace;
    std::size_t column;
    static void Write(void* self, std::int64_t tick, double margin) {
      auto* tc = static_cast<TraceColumn*>(self);
      if (tc->trace && tick >= 0 && static_cast<std::size_t>(tick) < tc->trace->rows.size())
        tc->trace->rows[static_cast<std::size_t>(tick)][tc->column] = margin;
    }
  };
  for (std::size_t mi = 0; mi < monitors.size(); ++mi) {
    TraceColumn tc{trace, margin_base + mi};
    monitors[mi]->Finish(&TraceColumn::Write, &tc);
  }

  const Truth& truth = plant_->GetTruth();
  result.sim_time_s = static_cast<double>(k) * dt;
  result.terminated_early = stopped && k < n_ticks;
  result.steps = truth.step_count;
  for (const auto& m : monitors) {
    Verdict v = m->GetVerdict();
    if (m->DetectsFall() && !v.passed && !result.fell) {
      result.fell = true;
      result.t_fall_s = v.first_violation_s;
      result.fall_reason = v.reason;
    }
    result.verdicts.push_back(std::move(v));
  }
  result.params.drawn = true;
  result.params.pushes = std::move(pushes);
  result.scenario = ScenarioToJson(realised);
  if (n_faults > 0) {
    // Evidence, one entry per fault of the campaign: when it became active and how far it
    // moved its signal (pushes: the force they applied [N]; channels: max |faulted − clean|).
    const std::vector<FaultEvidence> plant_evidence = plant_fault_count ? plant_->Evidence() : std::vector<FaultEvidence>{};
    std::vector<FaultRecord> evidence;
    for (std::size_t i = 0; i < n_faults; ++i) {
      const FaultSpec& f = c.faults[i];
      FaultRecord e;
      e.fault = i;
      e.channel = f.channel;
      e.type = f.type;
      e.present = present[i];
      std::optional<double> t_open, t_active;
      double effect = 0.0;
      if (present[i] && f.IsPush()) {
        t_open = t_active = push_evidence[i].t_first_s;
        effect = push_evidence[i].max_force_N;
      } else if (signals[i]) {
        e.value = signals[i]->fault().value;
        t_open = signals[i]->t_open_s();
        t_active = signals[i]->evidence().t_active_s;
        effect = signals[i]->evidence().max_abs_effect;
      } else if (plant_faults[i]) {
        e.value = plant_faults[i]->value;
        if (plant_faults[i]->t_start_s < result.sim_time_s) t_open = plant_faults[i]->t_start_s;
        for (const auto& pe : plant_evidence)
          if (pe.fault_index == plant_slot[i]) {
            t_active = pe.t_active_s;
            effect = pe.max_abs_effect;
          }
      }
      e.t_open_s = t_open;
      e.t_active_s = t_active;
      e.max_abs_effect = effect;
      evidence.push_back(std::move(e));
    }
    result.params.faults = std::move(evidence);
  }

  EpisodeFigures& fig = result.figures;
  fig.measured = true;
  if (exchange_times.size() >= 2)
    fig.mean_step_time_s = (exchange_times.back() - exchange_times.front()) /
                           static_cast<double>(exchange_times.size() - 1);
  const Vec3 d = truth.com_W - com_start;
  fig.com_displacement_W_m = {d.x(), d.y()};
  fig.mean_speed_mps = result.sim_time_s > 0 ? std::hypot(d.x(), d.y()) / result.sim_time_s : 0.0;
  fig.heading_change_rad = truth.SupportFoot().pose.yaw_rad;
  const PlantCounters pc = plant_->Counters();
  fig.integrator_steps = pc.integrator_steps - counters_start.integrator_steps;
  fig.rhs_evaluations = pc.rhs_evaluations - counters_start.rhs_evaluations;
  if (!error.empty()) fig.error = error;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace gaitproof
