#include "analysis/falsify.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include "core/files.h"
#include <map>
#include <memory>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "engine/episode.h"
#include "engine/faults.h"
#include "engine/session.h"
#include "store/store.h"

namespace gaitproof {

namespace {

[[noreturn]] void Bad(const std::string& option, const std::string& what) {
  throw InputError("falsify: " + option + ": " + what);
}

// ---------------------------------------------------------------------------------------------
// pagmo's side: a problem that records the candidates it is asked for, or serves their results.

struct BatchState {
  bool record{true};
  std::vector<pagmo::vector_double> asked;
  std::map<pagmo::vector_double, double> served;
};

struct BatchedProblem {
  std::shared_ptr<BatchState> state;
  std::size_t n{1};
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (state->record) {
      state->asked.push_back(x);
      return {0.0};
    }
    const auto it = state->served.find(x);
    if (it == state->served.end()) throw RuntimeFailure("falsify: CMA-ES asked for a candidate its recorded pass did not draw");
    return {it->second};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
  std::string get_name() const { return "gaitproof batched scenario objective"; }
};

/// A Latin hypercube of `m` points in [0, 1]^n from the stream.
std::vector<std::vector<double>> LatinHypercube(std::size_t n, std::size_t m, RandomStream& rng) {
  std::vector<std::vector<double>> pts(m, std::vector<double>(n));
  for (std::size_t d = 0; d < n; ++d) {
    std::vector<std::size_t> perm(m);
    for (std::size_t i = 0; i < m; ++i) perm[i] = i;
    for (std::size_t i = m; i > 1; --i) std::swap(perm[i - 1], perm[rng.UniformIndex(i)]);
    for (std::size_t i = 0; i < m; ++i) pts[i][d] = (static_cast<double>(perm[i]) + rng.Uniform01()) / static_cast<double>(m);
  }
  return pts;
}


}  // namespace

// ---------------------------------------------------------------------------------------------

std::int64_t MinimiseBatched(std::size_t n, std::int64_t budget, const std::string& optimizer, std::uint64_t seed,
                             const std::function<std::vector<double>(const std::vector<std::vector<double>>&)>& evaluate,
                             const std::function<bool()>& stop) {
  std::int64_t used = 0;
  RandomStream rng(seed, 0, "falsify/" + optimizer);
  if (optimizer == "random") {
    const std::int64_t batch = 16;
    while (used < budget && !stop()) {
      const std::int64_t m = std::min(batch, budget - used);
      std::vector<std::vector<double>> pts(static_cast<std::size_t>(m), std::vector<double>(n));
      for (auto& p : pts)
        for (auto& x : p) x = rng.Uniform01();
      evaluate(pts);
      used += m;
    }
    return used;
  }
  // CMA-ES or xNES: population 4 + 3 ln n (at least 5, pagmo's minimum), restarted from a
  // fresh Latin hypercube whenever pagmo's own exit conditions end a run.
  const auto lambda = static_cast<std::size_t>(std::max(5.0, 4.0 + std::floor(3.0 * std::log(static_cast<double>(n)))));
  unsigned restart = 0;
  while (used < budget && !stop()) {
    auto state = std::make_shared<BatchState>();
    pagmo::problem prob{BatchedProblem{state, n}};
    const auto m = static_cast<std::size_t>(std::min<std::int64_t>(static_cast<std::int64_t>(lambda), budget - used));
    const std::vector<std::vector<double>> init = LatinHypercube(n, m, rng);
    const std::vector<double> f0 = evaluate(init);
    used += static_cast<std::int64_t>(m);
    if (m < lambda || stop()) break;
    pagmo::population pop{prob, 0u, static_cast<unsigned>(seed + restart)};
    for (std::size_t i = 0; i < m; ++i) pop.push_back(init[i], {f0[i]});
    const auto algo_seed = static_cast<unsigned>(seed * 7919u + restart);
    pagmo::algorithm algo = optimizer == "xnes"
                                ? pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, 0.3, 1e-12, 1e-12, true, true, algo_seed)}
                                : pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, 0.3, 1e-12, 1e-12, true, true, algo_seed)};
    for (;;) {
      if (used >= budget || stop()) return used;
      // The recorded pass on a copy: the generation's candidates, drawn as the real pass will.
      state->record = true;
      state->asked.clear();
      {
        pagmo::algorithm dry = algo;
        dry.evolve(pop);
      }
      state->record = false;
      if (state->asked.empty()) break;  // pagmo's exit conditions (flat population, tiny step): restart
      std::vector<std::vector<double>> ask(state->asked.begin(), state->asked.end());
      const auto room = static_cast<std::size_t>(budget - used);
      if (ask.size() > room) ask.resize(room);
      const std::vector<double> f = evaluate(ask);
      used += static_cast<std::int64_t>(ask.size());
      if (ask.size() < state->asked.size() || stop()) return used;
      state->served.clear();
      for (std::size_t i = 0; i < ask.size(); ++i) state->served[ask[i]] = f[i];
      pop = algo.evolve(pop);
    }
    ++restart;
  }
  return used;
}

void CheckFalsifyOptions(const Campaign& c, const FalsifyOptions& o) {
  bool known = false;
  std::string ids;
  for (const Requirement& r : c.requirements.set.requirements) {
    known = known || r.id == o.requirement;
    ids += (ids.empty() ? "" : ", ") + r.id;
  }
  if (!known) Bad("--requirement", "campaign '" + c.name + "' has no requirement '" + o.requirement + "' (it has: " + ids + ")");
  if (o.budget < 1) Bad("--budget", "expected at least 1 episode, got " + std::to_string(o.budget));
  if (o.optimizer != "cmaes" && o.optimizer != "xnes" && o.optimizer != "random")
    Bad("--optimizer", "expected cmaes, xnes or random, got '" + o.optimizer + "'");
  // Searchable at all? (Occurrence counts are known only after a run; one occurrence per push
  // fault is enough to tell.)
  std::vector<std::int64_t> one(c.faults.size(), 1);
  SearchDimensions(c, one, o.search_timing);
}

nlohmann::json FalsifyOptionsJson(const FalsifyOptions& o) {
  return {{"requirement", o.requirement}, {"budget", o.budget},           {"optimizer", o.optimizer},
          {"seed", o.seed},               {"minimise_impulse", o.minimise_impulse}, {"search_timing", o.search_timing}};
}

nlohmann::json FalsifyResult::ToJson(const FalsifyOptions& o) const {
  auto fin = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"requirement", o.requirement},
          {"optimizer", o.optimizer},
          {"seed", o.seed},
          {"budget", o.budget},
          {"minimise_impulse", o.minimise_impulse},
          {"search_timing", o.search_timing},
          {"dimensions", dimensions},
          {"episodes", episodes},
          {"episodes_to_first_falsification", first_falsified >= 0 ? nlohmann::json(first_falsified) : nlohmann::json(nullptr)},
          {"falsified", first_falsified >= 0},
          {"best_robustness", fin(best_robustness)},
          {"best_row", best_row},
          {"best_scenario", ScenarioToJson(best_scenario)},
          {"best_impulse_Ns", best_impulse_Ns},
          {"smallest_impulse_row", smallest_impulse_row},
          {"replay", best_row >= 0 ? nlohmann::json("gaitproof replay " + db_path + " --episode " + std::to_string(best_row) +
                                                    " --trace falsifier.csv")
                                   : nlohmann::json(nullptr)},
          {"best_so_far", best_so_far},
          {"wall_time_s", wall_time_s}};
}

FalsifyResult RunFalsify(const Campaign& c, const FalsifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckFalsifyOptions(c, options);
  if (options.run.out_dir.empty()) Bad("--out", "expected an output folder");
  FalsifyResult res;
  res.db_path = (std::filesystem::path(options.run.out_dir) / "results.db").string();
  res.json_path = (std::filesystem::path(options.run.out_dir) / "falsify.json").string();
  if (!options.run.resume && std::filesystem::exists(res.db_path))
    throw InputError(res.db_path + ": results database already exists; give a new --out folder, or continue it with --resume");

  const std::vector<std::int64_t> occurrences = PushOccurrencesUnpushed(c);
  const std::vector<SearchDimension> dims = SearchDimensions(c, occurrences, options.search_timing);
  res.dimensions = dims.size();

  std::filesystem::create_directories(options.run.out_dir);
  ScenarioSession session(
      c, SessionOptionsFor(options.run, res.db_path, "falsify", {{"falsify_options", FalsifyOptionsJson(options)}}));
  const NoiseKey noise{c.seed, 0};
  const bool tty = isatty(STDERR_FILENO) != 0;
  double max_impulse = 0.0;  // the box's largest total impulse, for the impulse objective's scale
  {
    std::vector<double> hi(dims.size(), 1.0);
    max_impulse = std::max(TotalImpulse(ScenarioAt(c, dims, occurrences, hi, noise)), 1e-9);
  }
  std::int64_t seq = 0;
  auto evaluate = [&](const std::vector<std::vector<double>>& pts) {
    std::vector<Scenario> scen;
    std::vector<nlohmann::json> origins;
    for (const auto& u : pts) {
      scen.push_back(ScenarioAt(c, dims, occurrences, u, noise));
      origins.push_back({{"kind", "falsify"}, {"optimizer", options.optimizer}, {"seed", options.seed}, {"evaluation", seq + static_cast<std::int64_t>(origins.size())}});
    }
    const std::vector<EpisodeResult> rs = session.Run(scen, origins);
    std::vector<double> obj(rs.size());
    for (std::size_t k = 0; k < rs.size(); ++k) {
      ++seq;
      const Verdict* v = FindVerdict(rs[k], options.requirement);
      double rob = v && std::isfinite(v->worst_margin) ? v->worst_margin / v->char_scale : 10.0;
      const bool falsified = v && !v->passed;
      if (falsified) rob = std::min(rob, -1e-12);
      const double J = TotalImpulse(scen[k]);
      if (falsified && res.first_falsified < 0) res.first_falsified = seq;
      if (rob < res.best_robustness) res.best_robustness = rob;
      if (falsified && (res.smallest_impulse_row < 0 || J < res.best_impulse_Ns)) {
        res.smallest_impulse_row = rs[k].index;
        res.best_impulse_Ns = J;
      }
      const bool take = options.minimise_impulse ? (falsified && rs[k].index == res.smallest_impulse_row)
                                                 : (rob <= res.best_robustness);
      if (take || res.best_row < 0) {
        res.best_row = rs[k].index;
        res.best_scenario = scen[k];
      }
      res.best_so_far.push_back(res.best_robustness);
      // The objective: robustness; after the first falsifier, in impulse mode, the impulse of a
      // falsifier (scaled into [-1, 0)) ranks below every non-falsifying robustness (>= 0).
      obj[k] = options.minimise_impulse && falsified ? J / max_impulse - 1.0 : rob;
    }
    if (options.run.progress && (tty || seq % 50 < static_cast<std::int64_t>(rs.size()))) {
      std::fprintf(stderr, tty ? "\rfalsify: %lld/%lld episodes, best robustness %.4g%s   " : "falsify: %lld/%lld episodes, best robustness %.4g%s\n",
                   static_cast<long long>(seq), static_cast<long long>(options.budget), res.best_robustness,
                   res.first_falsified >= 0 ? " (falsified)" : "");
      std::fflush(stderr);
    }
    return obj;
  };
  auto stop = [&] {
    if (StopRequested(options.run, session.store()->Count()))
      res.interrupted = true;
    return res.interrupted || (!options.minimise_impulse && res.first_falsified >= 0);
  };
  res.episodes = MinimiseBatched(dims.size(), options.budget, options.optimizer, options.seed, evaluate, stop);
  if (options.run.progress && tty) std::fputc('\n', stderr);
  res.episodes = session.store()->Count();
  res.resumed_episodes = session.resumed_episodes();
  if (res.interrupted) {
    res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json j = res.ToJson(options);
  WriteFileAtomically(res.json_path, j.dump(1) + "\n");
  session.mutable_store()->SetInfo("falsify", j);
  session.mutable_store()->MarkComplete();
  return res;
}

}  // namespace gaitproof
