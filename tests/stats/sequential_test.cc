// The anytime-valid confidence sequence: closed forms, the interval's ends, time-uniform
// coverage under looks after every episode (where repeated fixed-n intervals lose theirs), and
// the sequential decision.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>

#include "core/error.h"
#include "stats/stats.h"
#include "stats/sequential.h"

using namespace gaitproof;
using namespace gaitproof::stats;

TEST_CASE("With no failure the sequence's upper end has its closed form") {
  // Prior Beta(1, b): M_n(p) = b / ((b + n) (1 - p)^n), so hi = 1 - (alpha b / (b + n))^(1/n).
  for (double p0 : {1e-2, 1e-3}) {
    const BetaBinomialSequence cs = BetaBinomialSequence::ForBound(p0, 0.05);
    const double b = (1.0 - p0) / p0;
    for (std::int64_t n : {1, 10, 1000, 100000}) {
      const double closed = -std::expm1(std::log(0.05 * b / (b + static_cast<double>(n))) / static_cast<double>(n));
      const RateInterval at = cs.At(0, n);
      CHECK(at.lo == 0.0);
      CHECK(at.hi == Approx(closed).epsilon(1e-9));
    }
  }
}

TEST_CASE("The interval holds k/n and its ends sit where the mixture ratio reaches 1/alpha") {
  const BetaBinomialSequence cs(0.05, 1.0, 1.0);
  for (auto [k, n] : {std::pair<std::int64_t, std::int64_t>{1, 10}, {5, 100}, {50, 1000}, {999, 1000}, {10, 10}}) {
    const RateInterval at = cs.At(k, n);
    const double p_hat = static_cast<double>(k) / static_cast<double>(n);
    CHECK(at.lo <= p_hat);
    CHECK(at.hi >= p_hat);
    const double threshold = std::log(20.0);
    if (at.lo > 0.0) CHECK(cs.LogMixtureRatio(k, n, at.lo) == Approx(threshold).epsilon(1e-5));
    if (at.hi < 1.0) CHECK(cs.LogMixtureRatio(k, n, at.hi) == Approx(threshold).epsilon(1e-5));
    // Just inside, the ratio is below the threshold.
    CHECK(cs.LogMixtureRatio(k, n, 0.5 * (at.lo + at.hi)) < threshold);
  }
  CHECK(cs.At(0, 0).lo == 0.0);
  CHECK(cs.At(0, 0).hi == 1.0);
  CHECK(cs.At(10, 10).hi == 1.0);
  CHECK_THROWS_AS(cs.At(3, 2), InputError);
  CHECK_THROWS_AS(BetaBinomialSequence(0.0, 1.0, 1.0), InputError);
  CHECK_THROWS_AS(BetaBinomialSequence::ForBound(0.0, 0.05), InputError);
}

TEST_CASE("Looked at after every episode the sequence keeps its coverage and repeated Clopper-Pearson does not") {
  // 1000 streams of 500 episodes at p = 0.1, a look after each episode. A miss is a stream
  // in which the interval excludes the true p at any look.
  const double p = 0.1, alpha = 0.05;
  const BetaBinomialSequence cs(alpha, 1.0, 1.0);
  std::mt19937_64 rng(20261224);
  std::bernoulli_distribution fail(p);
  int cs_misses = 0, cp_misses = 0;
  const int streams = 1000, episodes = 500;
  for (int s = 0; s < streams; ++s) {
    std::int64_t k = 0;
    bool cs_missed = false, cp_missed = false;
    for (std::int64_t n = 1; n <= episodes; ++n) {
      k += fail(rng) ? 1 : 0;
      if (!cs_missed) {
        const RateInterval at = cs.At(k, n);
        cs_missed = p < at.lo || p > at.hi;
      }
      if (!cp_missed && n % 10 == 0) {
        const ProbabilityInterval at = ClopperPearsonInterval(k, n, 1.0 - alpha);
        cp_missed = p < at.lo || p > at.hi;
      }
    }
    cs_misses += cs_missed;
    cp_misses += cp_missed;
  }
  const double sigma = std::sqrt(alpha * (1 - alpha) / streams);
  INFO("sequence misses " << cs_misses << ", repeated Clopper-Pearson misses " << cp_misses << " of " << streams);
  CHECK(cs_misses < streams * (alpha + 3 * sigma));
  CHECK(cp_misses > streams * (alpha + 3 * sigma));  // the contrast: optional looks break it
}

TEST_CASE("A sequential decision stands once made and says when it came") {
  SequentialDecision d(1e-3, 0.05);
  const std::int64_t needed = d.FailureFreeEpisodesToMeet(0, 0);
  // Anytime validity costs episodes: more than the 2995 a single fixed-n look needs.
  CHECK(needed > *MinimumTrials(0, 1e-3, 0.95));
  CHECK(needed < 3 * *MinimumTrials(0, 1e-3, 0.95));
  CHECK(d.Look(0, needed - 1) == Decision::kInconclusive);
  CHECK(d.Look(0, needed) == Decision::kMeets);
  CHECK(d.decided_at_n() == needed);
  CHECK(d.Look(5, needed + 100) == Decision::kMeets);  // stands
  CHECK(d.looks() == 3);
  CHECK_THROWS_AS(d.Look(4, needed + 200), InputError);

  SequentialDecision f(1e-2, 0.05);
  std::int64_t k = 0, n = 0;
  while (f.decision() == Decision::kInconclusive && n < 100000) {
    n += 100;
    k += 5;  // a 5 % failure rate against an allowed 1 %
    f.Look(k, n);
  }
  CHECK(f.decision() == Decision::kFails);
  CHECK(f.interval().lo > 1e-2);
  CHECK(std::string(DecisionName(Decision::kInconclusive)) == "inconclusive");
}
