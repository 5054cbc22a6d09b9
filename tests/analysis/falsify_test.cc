#include <catch2/catch.hpp>

#include "store/record_codec.h"
#include "engine/engine_test_util.h"  // ScratchDir

// Built with pagmo 2 only (scripts/setup.sh installs it); without it there is no falsify.
#ifdef GAITPROOF_HAVE_FALSIFY

#include <cmath>
#include <filesystem>

#include "analysis/falsify.h"
#include "engine/episode.h"
#include "store/store.h"

using namespace gaitproof;

namespace {

/// A shifted sphere on [0, 1]^n: minimum 0 at x* = (0.8, 0.2, 0.8, ...).
double Sphere(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double c = i % 2 ? 0.2 : 0.8;
    s += (x[i] - c) * (x[i] - c);
  }
  return s;
}

struct Run {
  double best{1e300};
  std::int64_t used{0};
  std::vector<std::size_t> batch_sizes;
};

Run Minimise(const std::string& optimizer, std::size_t n, std::int64_t budget, std::uint64_t seed,
             double target = -1.0) {
  Run r;
  r.used = MinimiseBatched(
      n, budget, optimizer, seed,
      [&](const std::vector<std::vector<double>>& pts) {
        r.batch_sizes.push_back(pts.size());
        std::vector<double> f;
        for (const auto& p : pts) {
          REQUIRE(p.size() == n);
          for (double x : p) REQUIRE((x >= 0.0 && x <= 1.0));
          f.push_back(Sphere(p));
          r.best = std::min(r.best, f.back());
        }
        return f;
      },
      [&] { return r.best < target; });
  return r;
}

}  // namespace

TEST_CASE("The CMA-ES wiring minimises an analytic objective in parallel batches, deterministically") {
  const Run a = Minimise("cmaes", 6, 600, 3);
  CHECK(a.used == 600);
  CHECK(a.best < 1e-4);  // CMA-ES converges on a sphere
  // Whole generations are handed over as batches (population 4 + 3 ln 6 = 9).
  CHECK(a.batch_sizes.front() == 9);
  CHECK(a.batch_sizes.size() > 10);
  // The same seed gives the same search path.
  const Run b = Minimise("cmaes", 6, 600, 3);
  CHECK(a.best == b.best);
  CHECK(a.batch_sizes == b.batch_sizes);
  // Far better than uniform random search at equal budget.
  const Run u = Minimise("random", 6, 600, 3);
  CHECK(u.best > 100 * a.best);
  // It stops when asked to.
  const Run s = Minimise("cmaes", 6, 600, 3, 0.05);
  CHECK(s.used < 600);
  CHECK(s.best < 0.05);
}

TEST_CASE("The xNES wiring minimises an analytic objective in parallel batches, deterministically") {
  const Run a = Minimise("xnes", 6, 900, 3);
  CHECK(a.used == 900);
  CHECK(a.batch_sizes.front() == 9);
  CHECK(a.batch_sizes.size() > 10);
  const Run b = Minimise("xnes", 6, 900, 3);
  CHECK(a.best == b.best);
  CHECK(a.batch_sizes == b.batch_sizes);
  // Far better than uniform random search at equal budget.
  const Run u = Minimise("random", 6, 900, 3);
  CHECK(u.best > 100 * a.best);
}

TEST_CASE("A small falsification on the LIPM finds a fall, stores every episode, and the falsifier replays") {
  const auto dir = gaitproof::testing::ScratchDir("falsify_small");
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  FalsifyOptions o;
  o.requirement = "FALL-01";
  o.budget = 120;
  o.seed = 1;
  o.run.progress = false;
  o.run.threads = 2;
  o.run.out_dir = dir.string();
  const FalsifyResult r = RunFalsify(c, o);
  REQUIRE(r.first_falsified > 0);
  CHECK(r.best_robustness < 0.0);
  CHECK(r.dimensions == 3 * 4);  // force x, y, z of each of the 4 gait-cycle pushes in 8 s
  auto store = ResultStore::Open(r.db_path, true);
  CHECK(store->Kind() == "falsify");
  CHECK(store->Count() == r.episodes);
  const EpisodeResult row = store->Read(r.best_row);
  CHECK(row.fell);
  EpisodeRequest q;
  q.index = row.index;
  q.scenario = ScenarioFromJson(row.scenario, "row");
  q.origin = OriginToJson(row.origin);
  const Campaign stored = LoadResolvedCampaign(store->ReadManifest().config, "manifest");
  CHECK(ResultToJson(EpisodeRunner(stored).Run(q)).dump() == ResultToJson(row).dump());
  // Same seed, same path, with one thread.
  const auto dir1 = gaitproof::testing::ScratchDir("falsify_small_1");
  o.run.threads = 1;
  o.run.out_dir = dir1.string();
  const FalsifyResult r1 = RunFalsify(c, o);
  CHECK(r1.first_falsified == r.first_falsified);
  CHECK(r1.best_so_far == r.best_so_far);
}

TEST_CASE("Falsification options are checked, naming the option") {
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  FalsifyOptions o;
  o.requirement = "NOPE-01";
  CHECK_THROWS_WITH(CheckFalsifyOptions(c, o), Catch::Contains("--requirement") && Catch::Contains("FALL-01"));
  o.requirement = "FALL-01";
  o.budget = 0;
  CHECK_THROWS_WITH(CheckFalsifyOptions(c, o), Catch::Contains("--budget"));
  o.budget = 10;
  o.optimizer = "annealing";
  CHECK_THROWS_WITH(CheckFalsifyOptions(c, o), Catch::Contains("--optimizer"));
  o.optimizer = "xnes";
  CHECK_NOTHROW(CheckFalsifyOptions(c, o));
  o.optimizer = "cmaes";
  Campaign fixed = c;
  fixed.faults[0].push().force_N.x = Distribution::Fixed(1.0);
  fixed.faults[0].push().force_N.y = Distribution::Fixed(1.0);
  fixed.faults[0].push().force_N.z = Distribution::Fixed(1.0);
  CHECK_THROWS_WITH(CheckFalsifyOptions(fixed, o), Catch::Contains("no searchable parameter"));
  o.search_timing = true;
  CHECK_NOTHROW(CheckFalsifyOptions(fixed, o));
}

#endif  // GAITPROOF_HAVE_FALSIFY
