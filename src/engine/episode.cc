#include "engine/episode.h"

#include <chrono>
#include <cmath>
#include <exception>

#include "engine/plants.h"
#include "monitors/registry.h"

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

EpisodeRunner::EpisodeRunner(const Campaign& campaign)
    : campaign_(campaign), plant_(MakePlant(campaign)) {}

EpisodeRunner::~EpisodeRunner() = default;

namespace {

/// Runtime state of one fault's trigger.
struct TriggerState {
  std::int64_t occurrences{0};
  double next_time_s{0.0};   // for at_s / period triggers
  bool done{false};
};

/// A push in effect, for the trace's push columns.
struct ActivePush {
  double t0, t1;
  Vec3 force_W;
};

}  // namespace

EpisodeResult EpisodeRunner::Run(std::int64_t index, Trace* trace) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Campaign& c = campaign_;
  const RobotSpec& spec = c.robot.spec;
  const double dt = c.controller.period_s;
  const double nominal_step_s = spec.gait.step_time_s;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(c.duration_s / dt));

  EpisodeResult result;
  result.index = index;
  result.seed = c.seed;
  nlohmann::json pushes = nlohmann::json::array();

  std::unique_ptr<Controller> controller = MakeController(c.controller, spec);
  std::vector<std::unique_ptr<Monitor>> monitors = MakeMonitors(c.requirements.set, spec);

  const VelocityCommand v0 = c.CommandAt(0.0);
  const InitialState init = controller->NominalStart(v0);
  plant_->Reset(init, RandomStream(c.seed, static_cast<std::uint64_t>(index), "plant"));

  std::vector<TriggerState> triggers(c.faults.size());
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    const TriggerSpec& t = c.faults[i].trigger;
    triggers[i].next_time_s = t.at_s ? *t.at_s : t.from_s;
  }
  std::vector<ActivePush> active;

  // Counters are differences over this episode: the plant is reused across episodes.
  const PlantCounters counters_start = plant_->Counters();
  Feedback fb = plant_->GetFeedback();
  controller->Reset(fb, v0);
  std::int64_t last_step = fb.step_count;
  std::vector<double> exchange_times;
  const Vec3 com_start = plant_->GetTruth().com_W;

  if (trace) {
    trace->columns = TraceColumns();
    trace->rows.clear();
  }

  // Adds occurrence k of fault i, starting at t_start; the draws depend only on (i, k).
  auto fire = [&](std::size_t i, double t_start, const Truth& truth_now, double t_now) {
    const FaultSpec& f = c.faults[i];
    TriggerState& st = triggers[i];
    RandomStream rng(c.seed, static_cast<std::uint64_t>(index),
                     "fault/" + std::to_string(i) + "/" + std::to_string(st.occurrences));
    Push p;
    p.t_start_s = t_start;
    p.force_W = Vec3(f.force_N.x.Sample(rng), f.force_N.y.Sample(rng), f.force_N.z.Sample(rng));
    p.duration_s = f.duration_s.Sample(rng);
    plant_->AddPush(p);
    active.push_back({p.t_start_s, p.t_start_s + p.duration_s, p.force_W});
    const double t_in_step = truth_now.t_since_exchange_s + (t_start - t_now);
    pushes.push_back({{"fault", i},
                      {"t_s", p.t_start_s},
                      {"duration_s", p.duration_s},
                      {"force_N", {p.force_W.x(), p.force_W.y(), p.force_W.z()}},
                      {"impulse_Ns", p.force_W.norm() * p.duration_s},
                      {"support", SideName(truth_now.support)},
                      {"phase", t_in_step / nominal_step_s},
                      {"step", truth_now.step_count}});
    ++st.occurrences;
  };

  bool stopped = false;
  double t = 0.0;
  std::int64_t k = 0;
  std::string error;
  try {
    for (; k < n_ticks; ++k) {
      t = static_cast<double>(k) * dt;
      const Truth& truth0 = plant_->GetTruth();
      fb = plant_->GetFeedback();

      // Fault triggers, evaluated at the start of each tick.
      const bool exchanged = fb.step_count != last_step;
      if (exchanged) {
        exchange_times.push_back(truth0.t_s - truth0.t_since_exchange_s);
        last_step = fb.step_count;
      }
      for (std::size_t i = 0; i < c.faults.size(); ++i) {
        const TriggerSpec& ts = c.faults[i].trigger;
        TriggerState& st = triggers[i];
        if (st.done) continue;
        if (ts.every == "step" || ts.every == "gait_cycle") {
          if (!exchanged) continue;
          const double t_ex = truth0.t_s - truth0.t_since_exchange_s;
          if (t_ex >= ts.until_s) { st.done = true; continue; }
          // Half a period of slack: an exchange computed at 4.7999999 belongs to from_s = 4.8.
          if (t_ex + 0.5 * dt < ts.from_s) continue;
          if (ts.every == "gait_cycle" && truth0.support != Side::kRight) continue;
          fire(i, t, truth0, t);
        } else {
          // at_s and period: fire at the exact time if it falls inside this tick.
          if (st.next_time_s >= ts.until_s || st.next_time_s >= c.duration_s) { st.done = true; continue; }
          if (st.next_time_s < t + dt) {
            fire(i, std::max(st.next_time_s, t), truth0, t);
            if (ts.at_s) st.done = true; else st.next_time_s += ts.period_s;
          }
        }
      }

      const VelocityCommand v = c.CommandAt(t);
      const StepCommand cmd = controller->Update(fb, v);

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
      bool terminal = false;
      for (auto& m : monitors) {
        m->Observe(truth, cmd, dt);
        terminal = terminal || m->Terminal();
      }
      if (truth.solver != SolverStatus::kOk) {
        result.status = "solver_failure";
        error = SolverStatusName(truth.solver);
        stopped = true;
      }
      if (terminal) stopped = true;
      if (stopped) {
        ++k;
        break;
      }
    }
  } catch (const InputError&) {
    throw;  // misuse of the plant interface is a bug in the campaign, not the episode
  } catch (const std::exception& e) {
    result.status = "solver_failure";
    error = e.what();
    stopped = true;
  }

  const Truth& truth = plant_->GetTruth();
  result.sim_time_s = static_cast<double>(k) * dt;
  result.terminated_early = stopped && k < n_ticks;
  result.steps = truth.step_count;
  for (const auto& m : monitors) {
    Verdict v = m->GetVerdict();
    if (v.monitor == "fall" && !v.passed) {
      result.fell = true;
      result.t_fall_s = v.first_violation_s;
      result.fall_reason = v.reason;
    }
    result.verdicts.push_back(std::move(v));
  }
  result.params = {{"pushes", std::move(pushes)}};

  nlohmann::json fig = nlohmann::json::object();
  if (exchange_times.size() >= 2) {
    fig["mean_step_time_s"] = (exchange_times.back() - exchange_times.front()) /
                              static_cast<double>(exchange_times.size() - 1);
  } else {
    fig["mean_step_time_s"] = nullptr;
  }
  const Vec3 d = truth.com_W - com_start;
  fig["com_displacement_W_m"] = {d.x(), d.y()};
  fig["mean_speed_mps"] = result.sim_time_s > 0 ? std::hypot(d.x(), d.y()) / result.sim_time_s : 0.0;
  fig["heading_change_rad"] = truth.SupportFoot().pose.yaw_rad;
  const PlantCounters pc = plant_->Counters();
  fig["integrator_steps"] = pc.integrator_steps - counters_start.integrator_steps;
  fig["rhs_evaluations"] = pc.rhs_evaluations - counters_start.rhs_evaluations;
  if (!error.empty()) fig["error"] = error;
  result.figures = std::move(fig);
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace gaitproof
