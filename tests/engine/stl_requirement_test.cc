// Formula requirements in an episode (monitors/stl_requirement.h, docs/requirements.md §4-§6):
// a formula equal to a built-in monitor gives its verdict exactly; the replayed trace carries
// every signal and the formula's margin per tick; the offline robustness over that trace equals
// the online verdict, for formulas with future windows (delayed output) too.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/monitor.h"
#include "stl/stl.h"
#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine_test_util.h"
#include "core/robot_spec.h"
#include "monitors/registry.h"
#include "monitors/stl_requirement.h"
#include "monitors/stl_signals.h"
#include "../monitors/truth_builders.h"

using namespace gaitproof;

namespace {

const char* kFormulaSet = R"yaml(
confidence: 0.95
constants: {zmp_safety_m: 0.005, tol_s: 0.024}
requirements:
  - {id: ZMP-01, monitor: zmp_in_support_polygon, safety_margin_m: 0.005, max_failure_probability: 0.01}
  - {id: CP-01, monitor: capture_point_bounded, max_failure_probability: 0.01}
  - {id: FALL-01, monitor: fall, max_failure_probability: 0.001}
  - {id: ZMP-STL, stl: "always zmp_margin >= zmp_safety_m", max_failure_probability: 0.01}
  - {id: CP-STL, stl: "always (cp_margin >= 0.0)", max_failure_probability: 0.01}
  - {id: ZMP-TOL, stl: "always (not historically[0,tol_s] (zmp_margin < 0.03))"}
  - {id: REC, stl: "always ((not push_active > 0.5 and once[0.008,0.008] push_active > 0.5) implies eventually[0,0.4] cp_margin >= 0.002)"}
  - {id: UNTIL, stl: "always (cp_margin > 0.004 until[0,0.2] zmp_margin > 0.035)"}
  - {id: FIRST, stl: "eventually[0,0.1] zmp_margin > 0.0399"}
)yaml";

Campaign SmokeWithFormulas(const std::string& name, double force_N = 10.0) {
  const auto dir = testing::ScratchDir(name);
  const std::string root = GAITPROOF_SOURCE_DIR;
  {
    std::ofstream out(dir / "set.yaml");
    out << kFormulaSet;
  }
  std::ofstream out(dir / "c.yaml");
  out << "name: stl-smoke\nplant: lipm\nrobot: " << root << "/spec/robots/gtx3.yaml\n"
      << "controller: {kind: capture_step, period_s: 0.008}\n"
      << "gait:\n  - {until_s: 8.0, vx_mps: 0.0625}\nduration_s: 8.0\nepisodes: 24\nseed: 7\n"
      << "requirements: set.yaml\n"
      << "faults:\n  - channel: push.com\n    trigger: {every: gait_cycle, from_s: 1.6}\n"
      << "    force_N: {x: {uniform: [" << -force_N << ", " << force_N << "]}, y: {uniform: [" << -force_N << ", "
      << force_N << "]}, z: {uniform: [-10, 10]}}\n"
      << "    pulse_s: 0.05\n";
  out.close();
  return LoadCampaign((dir / "c.yaml").string());
}

const Verdict& Find(const EpisodeResult& r, const std::string& id) {
  for (const Verdict& v : r.verdicts)
    if (v.requirement_id == id) return v;
  FAIL("no verdict " << id);
  return r.verdicts.front();
}

std::string Deterministic(const EpisodeResult& r) {
  nlohmann::json j = ResultToJson(r);
  j.erase("wall_time_s");
  return j.dump();
}

bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// The verdict's outcome and margin figures are equal, exactly.
void CheckSameMargins(const Verdict& a, const Verdict& b) {
  CHECK(a.passed == b.passed);
  CHECK(a.worst_margin == b.worst_margin);
  CHECK(a.t_worst_s == b.t_worst_s);
  CHECK(a.first_violation_s == b.first_violation_s);
  CHECK(a.violation_duration_s == b.violation_duration_s);
  CHECK(a.undefined_duration_s == b.undefined_duration_s);
  CHECK(a.n_samples == b.n_samples);
}

}  // namespace

TEST_CASE("stl: always zmp_margin >= 0.005 gives the built-in ZMP-01 verdict exactly, and CP likewise") {
  const Campaign c = SmokeWithFormulas("stl_builtin");
  EpisodeRunner runner(c);
  int failing = 0;
  for (std::int64_t i = 0; i < 24; ++i) {
    const EpisodeResult r = runner.Run(i);
    for (const auto& [builtin, formula] : {std::pair<std::string, std::string>{"ZMP-01", "ZMP-STL"}, {"CP-01", "CP-STL"}}) {
      const Verdict& a = Find(r, builtin);
      const Verdict& b = Find(r, formula);
      INFO("episode " << i << " " << builtin);
      CheckSameMargins(a, b);
      CHECK(b.unit == "m");
      CHECK(b.monitor == "stl");
      failing += !a.passed;
    }
  }
  CHECK(failing > 0);  // the comparison covers failing verdicts
}

TEST_CASE("stl: a runner's formula monitors keep no state from one episode to the next") {
  // Episodes with different outcomes in a row (early falls among them), each run again after
  // the others, equal a fresh runner's run of the same episode: every verdict, figure and trace
  // value.
  const Campaign c = SmokeWithFormulas("stl_reuse", 18.0);
  std::vector<std::string> fresh;
  std::vector<Trace> fresh_traces;
  int fell = 0, stood = 0;
  for (std::int64_t i = 0; i < 8; ++i) {
    EpisodeRunner one(c);
    Trace trace;
    const EpisodeResult r = one.Run(i, &trace);
    fresh.push_back(Deterministic(r));
    fresh_traces.push_back(trace);
    fell += r.fell && r.terminated_early;
    stood += !r.fell;
  }
  INFO(fell << " early falls, " << stood << " standing");
  CHECK(fell > 0);
  CHECK(stood > 0);
  EpisodeRunner runner(c);
  const std::vector<std::int64_t> order = {0, 1, 2, 3, 4, 5, 6, 7, 7, 3, 0, 5, 1, 6, 2, 4};
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::int64_t i = order[n];
    INFO("run " << n << ", episode " << i);
    Trace trace;
    const EpisodeResult r = n % 3 == 0 ? runner.Run(i, &trace) : runner.Run(i);
    CHECK(Deterministic(r) == fresh[static_cast<std::size_t>(i)]);
    if (n % 3 != 0) continue;
    const Trace& want = fresh_traces[static_cast<std::size_t>(i)];
    REQUIRE(trace.columns == want.columns);
    REQUIRE(trace.rows.size() == want.rows.size());
    bool same = true;
    for (std::size_t k = 0; k < want.rows.size(); ++k)
      for (std::size_t j = 0; j < want.rows[k].size(); ++j) same = same && Same(trace.rows[k][j], want.rows[k][j]);
    CHECK(same);
  }
}

TEST_CASE("stl: the replayed trace's signals give offline the online verdict of every formula") {
  const Campaign c = SmokeWithFormulas("stl_offline");
  EpisodeRunner runner(c);
  const double dt = c.controller.period_s;
  std::vector<stl::Signal> signals;
  int negative = 0;
  for (std::int64_t i = 0; i < 6; ++i) {
    Trace trace;
    const EpisodeResult r = runner.Run(i, &trace);
    // The trace's own columns are the signals (what `gaitproof stl check` reads).
    signals.clear();
    for (const std::string& col : trace.columns) signals.push_back({col, ""});
    std::vector<std::vector<double>> cols(trace.columns.size());
    std::vector<const double*> ptrs(trace.columns.size());
    for (std::size_t k = 0; k < trace.columns.size(); ++k) {
      cols[k] = trace.Values(trace.columns[k]);
      ptrs[k] = cols[k].data();
    }
    const std::vector<double> t = trace.Values("time_s");
    REQUIRE(t.size() == trace.rows.size());
    for (const Requirement& req : c.requirements.set.requirements) {
      if (req.stl.empty()) continue;
      INFO("episode " << i << " " << req.id);
      stl::Formula f = stl::Parse(req.stl, signals, c.requirements.set.constants.values);
      stl::Discretise(f, dt);
      const auto rho = stl::EvaluateOffline(f, ptrs, trace.rows.size());
      const int body = f.VerdictBody();
      MarginTracker tracker;
      if (body >= 0) {
        for (std::size_t k = 0; k < t.size(); ++k) tracker.Observe(t[k], rho[static_cast<std::size_t>(body)][k], dt);
        // The margin column holds the body's robustness at each tick, aligned despite the delay.
        const std::vector<double> m = trace.Values(MarginColumn(req.id));
        for (std::size_t k = 0; k < t.size(); ++k) CHECK(Same(m[k], rho[static_cast<std::size_t>(body)][k]));
      } else {
        tracker.Observe(t[0], rho[static_cast<std::size_t>(f.root)][0], dt);
      }
      Verdict expected;
      tracker.FillVerdict(&expected);
      const Verdict& v = Find(r, req.id);
      CheckSameMargins(v, expected);
      negative += v.worst_margin < 0;
    }
  }
  CHECK(negative > 0);
}

TEST_CASE("stl: the trace's push flag is set while a push acts") {
  const Campaign c = SmokeWithFormulas("stl_push");
  EpisodeRunner runner(c);
  Trace trace;
  runner.Run(0, &trace);
  const std::vector<double> flag = trace.Values("push_active");
  const std::vector<double> fx = trace.Values("push_x_N");
  long on = 0, agree = 0;
  for (std::size_t k = 0; k < flag.size(); ++k) {
    on += flag[k] > 0.5;
    agree += (flag[k] > 0.5) == (fx[k] != 0.0);
  }
  CHECK(on >= 6);  // 0.05 s pushes at 8 ms ticks, one every gait cycle from 1.6 s
  CHECK(agree == static_cast<long>(flag.size()));
}

TEST_CASE("stl: the shipped GTX-III requirement set loads and compiles at the campaigns' control period") {
  const RequirementSet set = LoadRequirementSet(std::string(GAITPROOF_SOURCE_DIR) + "/spec/requirements/walking_gtx3.yaml");
  const RobotSpec spec = LoadRobotSpec(std::string(GAITPROOF_SOURCE_DIR) + "/spec/robots/gtx3.yaml");
  const auto monitors = MakeMonitors(set, spec, 0.008);
  REQUIRE(monitors.size() == set.requirements.size());
  int formulas = 0;
  for (std::size_t i = 0; i < set.requirements.size(); ++i) {
    if (set.requirements[i].stl.empty()) continue;
    ++formulas;
    CHECK(monitors[i]->ReadsOtherMonitors());
    CHECK(monitors[i]->GetVerdict().unit == "m");
  }
  CHECK(formulas == 3);
  // REC-01 looks 0.8 s ahead: 100 ticks of delay.
  CHECK(monitors.back()->MarginDelayTicks() == 100);
  // The study set too.
  const RequirementSet study = LoadRequirementSet(std::string(GAITPROOF_SOURCE_DIR) + "/spec/requirements/gtx3_tolerance_study.yaml");
  CHECK(MakeMonitors(study, spec, 0.008).size() == study.requirements.size());
}

namespace {

// A walk-like Truth sequence that crosses every formula's thresholds: the ZMP sweeps across the
// sole's edge, the COM's velocity swings the capture point in and out of its region, pushes come
// and go, and the sample period changes twice (to 4 ms at tick 700, back to 8 ms at tick 760).
Truth SyntheticTruth(int k, double t) {
  Truth tr = test::NominalTruth(std::fmod(t, 0.4));
  tr.t_s = t;
  tr.zmp_W = Vec2(0.01 * std::sin(0.05 * k), 0.045 * std::sin(0.013 * k) + 0.004 * std::sin(0.7 * k));
  tr.com_vel_W = tr.com_vel_W + Vec3(0.25 * std::sin(0.021 * k), 0.3 * std::cos(0.017 * k), 0.0);
  tr.push_active = (k % 157) >= 140;
  if (k % 97 == 0) tr.zmp_valid = false;  // undefined samples
  return tr;
}

}  // namespace

TEST_CASE("stl: a set's formulas observed as one group give each formula's own monitor, tick by tick") {
  const std::string root = GAITPROOF_SOURCE_DIR;
  const RobotSpec spec = LoadRobotSpec(root + "/spec/robots/gtx3.yaml");
  const double period = 0.008;
  // The shipped GTX-III formulas (all of them reach the steady form) beside the built-ins that
  // provide zmp_margin and cp_margin; then the test set above (an atom and a formula without
  // an outermost always keep the general form).
  RequirementSet shipped = LoadRequirementSet(root + "/spec/requirements/walking_gtx3.yaml");
  {
    const RequirementSet campaign_set = LoadRequirementSet(root + "/spec/requirements/walking.yaml");
    std::vector<Requirement> all = campaign_set.requirements;
    for (const Requirement& r : shipped.requirements)
      if (!r.stl.empty()) all.push_back(r);
    shipped.requirements = all;
  }
  const RequirementSet mixed = SmokeWithFormulas("stl_group").requirements.set;
  for (const RequirementSet* set : std::vector<const RequirementSet*>{&shipped, &mixed}) {
    const CompiledRequirementSet compiled = CompileRequirementSet(*set, period);
    StlRequirementGroup group(*set, spec, compiled.formulas, compiled.used, compiled.provided);
    for (int episode = 0; episode < 2; ++episode) {  // the second after a Start (reset)
      std::vector<std::unique_ptr<Monitor>> owned(set->requirements.size());
      std::vector<std::unique_ptr<StlRequirementMonitor>> own(set->requirements.size());
      for (std::size_t i = 0; i < owned.size(); ++i) {
        const Requirement& r = set->requirements[i];
        if (r.stl.empty()) {
          owned[i] = MakeMonitor(r, spec);
        } else {
          own[i] = std::make_unique<StlRequirementMonitor>(r, set->constants.values, spec, period);
        }
      }
      group.Start(owned);
      const int ticks = episode == 0 ? 1200 : 730;  // the second ends in the 4 ms stretch
      int steady_ticks = 0, mismatches = 0;
      double t = 0.0;
      for (int k = 0; k < ticks; ++k) {
        const double dt = k >= 700 && k < 760 ? 0.004 : period;
        t += dt;
        const Truth tr = SyntheticTruth(k + 31 * episode, t);
        const StepCommand cmd;
        for (const auto& m : owned)
          if (m) m->Observe(tr, cmd, dt);
        steady_ticks += group.InSteadyForm();
        group.Observe(tr, cmd, dt);
        for (std::size_t i = 0; i < own.size(); ++i) {
          if (!own[i]) continue;
          own[i]->Observe(tr, cmd, dt);
          const double a = group.monitor(i)->LastMargin(), b = own[i]->LastMargin();
          if (!Same(a, b) || std::signbit(a) != std::signbit(b)) ++mismatches;
        }
      }
      CHECK(mismatches == 0);
      if (set == &shipped) {
        INFO("episode " << episode);
        CHECK(steady_ticks > ticks / 2);  // the steady form was exercised
      } else {
        CHECK(steady_ticks == 0);
      }
      for (std::size_t i = 0; i < own.size(); ++i) {
        if (!own[i]) continue;
        std::vector<std::pair<std::int64_t, double>> ga, gb;
        auto sink = [](void* c, std::int64_t tick, double m) {
          static_cast<std::vector<std::pair<std::int64_t, double>>*>(c)->emplace_back(tick, m);
        };
        group.monitor(i)->Finish(sink, &ga);
        own[i]->Finish(sink, &gb);
        INFO(set->requirements[i].id << ", episode " << episode);
        CHECK(ga.size() == gb.size());
        for (std::size_t j = 0; j < std::min(ga.size(), gb.size()); ++j) {
          CHECK(ga[j].first == gb[j].first);
          CHECK(Same(ga[j].second, gb[j].second));
        }
        const Verdict a = group.monitor(i)->GetVerdict(), b = own[i]->GetVerdict();
        CheckSameMargins(a, b);
      }
    }
  }
}
