#include <catch2/catch.hpp>

// Built with OpenTURNS only (scripts/setup.sh installs it); without it there is no estimate.
#ifdef GAITPROOF_HAVE_ESTIMATE

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/estimate.h"
#include "engine/episode.h"
#include "engine/engine_test_util.h"  // ScratchDir
#include "stats/stats.h"
#include "store/store.h"

using namespace gaitproof;

namespace {

double Phi(double x) { return boost::math::cdf(boost::math::normal(), x); }

/// g(u) = beta - sum(u) / sqrt(n): a half-space at distance beta from the origin, p = Phi(-beta).
BatchLimitState Linear(double beta, std::int64_t* calls = nullptr, std::vector<std::size_t>* batches = nullptr) {
  return [=](const std::vector<std::vector<double>>& pts) {
    std::vector<double> y;
    for (const auto& u : pts) {
      double s = 0.0;
      for (double v : u) s += v;
      y.push_back(beta - s / std::sqrt(static_cast<double>(u.size())));
    }
    if (calls) *calls += static_cast<std::int64_t>(pts.size());
    if (batches) batches->push_back(pts.size());
    return y;
  };
}

RareEventSettings Settings(const std::string& method, std::uint64_t seed, std::int64_t per_level = 1000,
                           std::int64_t budget = 20000) {
  RareEventSettings s;
  s.method = method;
  s.seed = seed;
  s.per_level = per_level;
  s.budget = budget;
  return s;
}

}  // namespace

TEST_CASE("Subset simulation meets a linear limit state's p = Phi(-beta) = 1e-5 in 2 and 20 dimensions") {
  const double beta = 4.264890794;  // Phi(-beta) = 1e-5
  const double p = Phi(-beta);
  for (std::size_t n : {std::size_t{2}, std::size_t{20}}) {
    INFO("dimensions " << n);
    double sum = 0.0;
    int covered = 0;
    const int runs = 20;
    for (int seed = 0; seed < runs; ++seed) {
      std::int64_t calls = 0;
      std::vector<std::size_t> batches;
      const RareEventEstimate e = EstimateInStandardSpace(n, Settings("subset", seed), Linear(beta, &calls, &batches));
      REQUIRE(e.converged);
      sum += e.probability;
      covered += (e.lo <= p && p <= e.hi) ? 1 : 0;
      // Every call is one step of the chains; the episodes counted are the calls made.
      CHECK(e.evaluations == calls);
      for (std::size_t b : batches) CHECK(b == 100);  // one step of the 100 chains per batch
      CHECK(e.evaluations <= 6000);  // 5 levels of 1000 reach 1e-5 with p0 = 0.1
      CHECK(e.level_thresholds.size() == e.level_probabilities.size());
      CHECK(e.level_thresholds.back() == Approx(0.0).margin(1e-12));
      CHECK(e.mc_equivalent > 10.0 * static_cast<double>(e.evaluations));
    }
    WARN("subset, " << n << " dimensions, p = 1e-5: mean estimate / p = " << sum / runs / p << ", covered " << covered << " of " << runs);
    CHECK(std::abs(sum / runs / p - 1.0) < 0.25);
    CHECK(covered >= 15);
  }
}

TEST_CASE("Subset simulation over 40 seeds: unbiased within 15 % and the 95 % interval covers the truth") {
  const double beta = 3.719016485;  // Phi(-beta) = 1e-4
  const double p = Phi(-beta);
  int covered = 0;
  double sum = 0.0;
  const int runs = 40;
  for (int seed = 0; seed < runs; ++seed) {
    const RareEventEstimate e = EstimateInStandardSpace(10, Settings("subset", 100 + seed, 500), Linear(beta));
    REQUIRE(e.converged);
    sum += e.probability;
    covered += (e.lo <= p && p <= e.hi) ? 1 : 0;
  }
  CHECK(std::abs(sum / runs / p - 1.0) < 0.15);
  // 95 % nominal; at least 33 of 40 (the binomial 1 % quantile at 0.95 is 34).
  CHECK(covered >= 33);
}

TEST_CASE("NAIS meets a linear limit state's p = 1e-5 with fewer episodes than plain Monte Carlo") {
  const double beta = 4.264890794;
  const double p = Phi(-beta);
  for (std::size_t n : {std::size_t{2}, std::size_t{10}}) {
    INFO("dimensions " << n);
    const RareEventEstimate e = EstimateInStandardSpace(n, Settings("nais", 3), Linear(beta));
    REQUIRE(e.converged);
    CHECK(std::abs(e.probability / p - 1.0) < 0.5);
    CHECK(e.ess > 10.0);
    CHECK(e.evaluations <= 10000);
  }
}

TEST_CASE("Plain Monte Carlo: failure count, exact Clopper-Pearson interval, the budget respected") {
  const double beta = 2.326347874;  // p = 0.01
  std::int64_t calls = 0;
  const RareEventEstimate e = EstimateInStandardSpace(3, Settings("mc", 5, 1000, 20000), Linear(beta, &calls));
  CHECK(e.evaluations == 20000);
  CHECK(calls == 20000);
  CHECK(e.probability == Approx(static_cast<double>(e.failures) / 20000.0));
  // The interval is src/stats' two-sided Clopper-Pearson interval on the count.
  const stats::ProbabilityInterval ci = stats::ClopperPearsonInterval(e.failures, 20000, 0.95);
  CHECK(e.lo == ci.lo);
  CHECK(e.hi == ci.hi);
  CHECK(e.lo < 0.01);
  CHECK(e.hi > 0.01);
  // Clopper-Pearson: 0 of 100 gives [0, 0.0362] at 95 % (two-sided, 2.5 % per tail).
  CHECK(stats::ClopperPearsonInterval(0, 100, 0.95).hi == Approx(0.036217).epsilon(1e-4));
  CHECK(stats::ClopperPearsonInterval(0, 100, 0.95).lo == 0.0);
}

TEST_CASE("The union of two limit states is estimated as the minimum of the two") {
  // Two half-spaces in orthogonal directions: independent events, p = 1 - (1 - p1)(1 - p2).
  const double b1 = 3.719016485, b2 = 3.540083799;  // 1e-4, 2e-4
  const double p = 1.0 - (1.0 - Phi(-b1)) * (1.0 - Phi(-b2));
  const BatchLimitState g = [&](const std::vector<std::vector<double>>& pts) {
    std::vector<double> y;
    for (const auto& u : pts) y.push_back(std::min(b1 - u[0], b2 - u[1]));
    return y;
  };
  double sum = 0.0;
  int covered = 0;
  const int runs = 20;
  for (int seed = 0; seed < runs; ++seed) {
    const RareEventEstimate e = EstimateInStandardSpace(4, Settings("subset", 200 + seed), g);
    REQUIRE(e.converged);
    sum += e.probability;
    covered += (e.lo <= p && p <= e.hi) ? 1 : 0;
  }
  WARN("subset, union of two half-spaces, p = " << p << ": mean estimate / p = " << sum / runs / p << ", covered " << covered << " of " << runs);
  CHECK(std::abs(sum / runs / p - 1.0) < 0.25);
  CHECK(covered >= 15);
}

TEST_CASE("A budget too small for the levels gives no estimate, and says so") {
  std::int64_t calls = 0;
  const RareEventEstimate e = EstimateInStandardSpace(2, Settings("subset", 1, 1000, 2500), Linear(4.26, &calls));
  CHECK_FALSE(e.converged);
  CHECK(std::isnan(e.probability));
  CHECK(e.evaluations <= 2500);
  CHECK(calls == e.evaluations);
  CHECK_THAT(e.note, Catch::Contains("budget"));
}

TEST_CASE("Bad rare-event settings are refused naming the option") {
  auto refuse = [](RareEventSettings s, const std::string& option) {
    INFO(option);
    CHECK_THROWS_WITH(EstimateInStandardSpace(2, s, Linear(3.0)), Catch::Contains(option));
  };
  refuse(Settings("importance", 0), "--method");
  refuse(Settings("subset", 0, 1000, 0), "--budget");
  refuse(Settings("subset", 0, 1, 100), "--per-level");
  refuse(Settings("subset", 0, 1000, 100), "--per-level");
  RareEventSettings s = Settings("subset", 0);
  s.p0 = 0.7;
  refuse(s, "--p0");
}

TEST_CASE("An estimate on the smoke campaign: the campaign's distributions, every episode stored, 'any' is the union") {
  const std::filesystem::path dir = testing::ScratchDir("estimate_smoke");
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  EstimateOptions o;
  o.requirement = "any";
  o.settings = Settings("mc", 4, 40, 120);
  o.run.threads = 2;
  o.run.progress = false;
  o.run.out_dir = (dir / "mc").string();
  const EstimateResult r = RunEstimate(c, o);
  CHECK(r.dims.size() == 12);  // 4 pushes x (x, y, z)
  const auto store = ResultStore::Open(r.db_path, true);
  REQUIRE(store->Count() == 120);
  std::int64_t any_failed = 0;
  double sum = 0.0, sum2 = 0.0;
  std::int64_t values = 0;
  for (std::int64_t i = 0; i < 120; ++i) {
    const EpisodeResult e = store->Read(i);
    bool failed = false;
    for (const Verdict& v : e.verdicts) failed = failed || !v.passed;
    any_failed += failed ? 1 : 0;
    for (const PushRecord& push : e.params.pushes)
      for (const double x : push.force_N) {
        CHECK(x >= -10.0);
        CHECK(x <= 10.0);
        sum += x;
        sum2 += x * x;
        ++values;
      }
  }
  // The estimate of "any" counts exactly the episodes where some verdict failed.
  CHECK(r.estimate.failures == any_failed);
  CHECK(static_cast<std::int64_t>(r.failure_rows.size()) == any_failed);
  // Uniform on [-10, 10]: mean 0, variance 100 / 3 (loose: a few hundred values).
  const double mean = sum / static_cast<double>(values);
  CHECK(std::abs(mean) < 1.5);
  CHECK(sum2 / static_cast<double>(values) - mean * mean == Approx(100.0 / 3.0).epsilon(0.2));
  // The JSON record is written and the database marked complete.
  CHECK(std::filesystem::exists(r.json_path));
  CHECK(store->GetInfo("estimate").has_value());
  // An episode of the estimate replays from its row to the same verdicts.
  const EpisodeResult stored = store->Read(r.failure_rows.empty() ? 0 : r.failure_rows.front());
  EpisodeRequest q;
  q.scenario = ScenarioFromJson(stored.scenario, "row");
  const EpisodeResult again = EpisodeRunner(c).Run(q);
  REQUIRE(again.verdicts.size() == stored.verdicts.size());
  for (std::size_t k = 0; k < again.verdicts.size(); ++k) {
    CHECK(again.verdicts[k].passed == stored.verdicts[k].passed);
    CHECK(again.verdicts[k].worst_margin == stored.verdicts[k].worst_margin);
  }
}

TEST_CASE("Campaigns an estimate cannot draw from are refused naming the fault") {
  const Campaign base = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  EstimateOptions o;
  o.requirement = "FALL-01";
  {
    Campaign c = base;
    c.faults[0].probability = 0.5;
    CHECK_THROWS_WITH(CheckEstimateOptions(c, o), Catch::Contains("faults[0]") && Catch::Contains("probability"));
  }
  {
    Campaign c = base;
    c.faults[0].push().force_N.x.law = dist::Choice{{-5.0, 5.0}};
    CHECK_THROWS_WITH(CheckEstimateOptions(c, o), Catch::Contains("force_N.x") && Catch::Contains("choice"));
  }
  o.requirement = "NOPE-01";
  CHECK_THROWS_WITH(CheckEstimateOptions(base, o), Catch::Contains("--requirement") && Catch::Contains("FALL-01"));
}

#endif  // GAITPROOF_HAVE_ESTIMATE

#ifdef GAITPROOF_HAVE_ESTIMATE
TEST_CASE("Coverage at p = 1e-4 over 100 seeds: subset in 10 and 30 dimensions, NAIS in 2 and 10") {
  const double beta = 3.719016485;  // Phi(-beta) = 1e-4
  const double p = Phi(-beta);
  struct Case {
    const char* method;
    std::size_t n;
    int min_covered;
  };
  // The goal is 90 of 100 nominal-95 % intervals containing the truth.
  for (const Case& k : {Case{"subset", 10, 90}, Case{"subset", 30, 90}, Case{"nais", 2, 90}, Case{"nais", 10, 85}}) {
    int covered = 0;
    double sum = 0.0, sum2 = 0.0, episodes = 0.0, cov = 0.0, cov_upper = 0.0;
    for (int seed = 0; seed < 100; ++seed) {
      const RareEventEstimate e = EstimateInStandardSpace(k.n, Settings(k.method, 1000 + seed), Linear(beta));
      REQUIRE(e.converged);
      covered += (e.lo <= p && p <= e.hi) ? 1 : 0;
      sum += e.probability;
      sum2 += e.probability * e.probability;
      episodes += static_cast<double>(e.evaluations);
      cov += e.cov / 100.0;
      cov_upper += e.cov_upper / 100.0;
    }
    const double mean = sum / 100.0;
    const double spread = std::sqrt(std::max(0.0, sum2 / 100.0 - mean * mean)) / mean;
    WARN(k.method << ", " << k.n << " dimensions, p = 1e-4, 100 seeds: " << covered << " intervals cover p; mean estimate / p = "
                  << mean / p << "; CoV over the seeds " << spread << ", reported " << cov << " (correlated levels "
                  << cov_upper << "); mean episodes " << episodes / 100.0);
    CHECK(covered >= k.min_covered);
  }
}

TEST_CASE("OpenTURNS 1.20's SubsetSampling with one block per level: the defect the block of p0 N avoids") {
  // With a block larger than the p0 N seeds, every point of a level is a one-step move from its
  // seed (the chains do not advance within a block): the estimates scatter far more than the
  // method's CoV says. Measured here as the spread of 40 estimates at p = 1e-4 in 2 dimensions.
  const double beta = 3.719016485;
  const double p = Phi(-beta);
  auto spread = [&](std::int64_t block) {
    double sum = 0.0, sum2 = 0.0;
    for (int seed = 0; seed < 40; ++seed) {
      RareEventSettings s = Settings("subset", 500 + seed, 1000);
      s.subset_block = block;
      const RareEventEstimate e = EstimateInStandardSpace(2, s, Linear(beta));
      REQUIRE(e.converged);
      sum += e.probability / p;
      sum2 += (e.probability / p) * (e.probability / p);
    }
    const double mean = sum / 40.0;
    return std::sqrt(std::max(0.0, sum2 / 40.0 - mean * mean)) / mean;
  };
  const double chains = spread(0), one_block = spread(1000);
  WARN("subset at p = 1e-4, 2 dimensions, 40 seeds: CoV of the estimates " << chains << " with blocks of p0 N, "
                                                                            << one_block << " with one block per level");
  CHECK(one_block > 1.5 * chains);
}

TEST_CASE("The 1e-5 goal on the linear limit state: subset, 30 dimensions, 2000 per level, 20 seeds") {
  const double beta = 4.264890794;  // Phi(-beta) = 1e-5
  const double p = Phi(-beta);
  double abs_err = 0.0, episodes = 0.0;
  int covered = 0;
  for (int seed = 0; seed < 20; ++seed) {
    const RareEventEstimate e = EstimateInStandardSpace(30, Settings("subset", 3000 + seed, 2000, 20000), Linear(beta));
    REQUIRE(e.converged);
    abs_err += std::abs(e.probability / p - 1.0) / 20.0;
    episodes += static_cast<double>(e.evaluations) / 20.0;
    covered += (e.lo <= p && p <= e.hi) ? 1 : 0;
  }
  WARN("subset, p = 1e-5, 30 dimensions, N = 2000, 20 seeds: mean absolute relative error " << abs_err << ", mean episodes "
                                                                                           << episodes << ", " << covered
                                                                                           << " of 20 intervals covering");
  CHECK(abs_err < 0.3);
  CHECK(episodes < 12000);
}
#endif

TEST_CASE("The union's robustness: the minimum, and a missing verdict fails it") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(UnionRobustness(inf, 0.3) == 0.3);
  CHECK(UnionRobustness(0.3, -0.1) == -0.1);
  CHECK(std::isnan(UnionRobustness(0.3, nan)));
  CHECK(std::isnan(UnionRobustness(nan, 0.3)));
  CHECK(std::isnan(UnionRobustness(inf, nan)));
  EpisodeResult r;  // an episode with no verdicts (a timeout before the monitors ran)
  CHECK(std::isnan(RequirementRobustness(r, "FALL-01")));
  double u = inf;
  for (const char* id : {"FALL-01", "CP-01"}) u = UnionRobustness(u, RequirementRobustness(r, id));
  CHECK_FALSE(u >= 0.0);  // counted as failed, as for one requirement
}
