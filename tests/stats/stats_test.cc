// Certification statistics against every worked number of docs/monitors.md §5.1 and §5.2.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "stats/stats.h"

using namespace gaitproof;
using namespace gaitproof::stats;

namespace {
struct CpRow {
  std::int64_t k;
  std::int64_t n;
  double alpha;
  double p_upper;
};
struct TrialsRow {
  std::int64_t k;
  double p;
  double alpha;
  std::int64_t n_min;
  double boost_real;
};
struct FisherRow {
  std::int64_t k_new, n_new, k_base, n_base;
  double p_greater, p_less, p_two;
};
}  // namespace

TEST_CASE("One-sided Clopper-Pearson upper bound matches every docs/monitors.md §5.1 row") {
  const CpRow rows[] = {
      {0, 100, 0.05, 0.02951304961},  {0, 3000, 0.05, 0.000998079012},
      {0, 2995, 0.05, 0.0009997444209}, {1, 100, 0.05, 0.04655981145},
      {2, 50, 0.05, 0.1206141554},    {3, 20, 0.05, 0.3436638043},
      {5, 1000, 0.05, 0.01048407691}, {5, 100000, 0.05, 0.0001051274512},
      {10, 1000, 0.01, 0.0200426059}, {0, 10, 0.10, 0.2056717653},
      {7, 7, 0.05, 1.0},
  };
  for (const auto& r : rows) {
    INFO("k = " << r.k << ", n = " << r.n << ", alpha = " << r.alpha);
    const double p_u = ClopperPearsonUpper(r.k, r.n, 1.0 - r.alpha);
    CHECK(p_u == Approx(r.p_upper).epsilon(2e-9));
    // The defining property: P(X <= k | n, p_U) = alpha (except k = n, where p_U = 1).
    if (r.k < r.n) CHECK(BinomialCdf(r.k, r.n, p_u) == Approx(r.alpha).epsilon(1e-6));
  }
  // The k = 0 closed form and the GenBinomApps doc example (0.0001051275, 7 digits).
  CHECK(ClopperPearsonUpper(0, 100, 0.95) == Approx(1.0 - std::pow(0.05, 1.0 / 100.0)).epsilon(1e-12));
  CHECK(ClopperPearsonUpper(5, 100000, 0.95) == Approx(0.0001051275).epsilon(1e-6));
  // 0 failures in 2,995 runs certify p <= 1e-3 at 95 %; 2,994 runs do not.
  CHECK(ClopperPearsonUpper(0, 2995, 0.95) <= 1e-3);
  CHECK(ClopperPearsonUpper(0, 2994, 0.95) > 1e-3);
  CHECK(ClopperPearsonUpper(0, 0, 0.95) == 1.0);
}

TEST_CASE("Minimum episodes match every docs/monitors.md §5.1 row, integer and Boost real") {
  const TrialsRow rows[] = {
      {0, 1e-3, 0.05, 2995, 2994.234158}, {1, 1e-3, 0.05, 4742, 4741.992259},
      {2, 1e-3, 0.05, 6294, 6293.645336}, {3, 1e-3, 0.05, 7752, 7751.279259},
      {5, 1e-3, 0.05, 10511, 10510.277862}, {0, 1e-2, 0.05, 299, 298.072852},
      {0, 1e-3, 0.01, 4603, 4602.867217}, {0, 1e-4, 0.05, 29956, 29955.824845},
  };
  for (const auto& r : rows) {
    INFO("k = " << r.k << ", p = " << r.p << ", alpha = " << r.alpha);
    CHECK(MinimumTrialsReal(r.k, r.p, 1.0 - r.alpha) == Approx(r.boost_real).margin(2e-6));
    const auto n_min = MinimumTrials(r.k, r.p, 1.0 - r.alpha);
    REQUIRE(n_min.has_value());
    CHECK(*n_min == r.n_min);
    // Smallest: n_min meets the bound, n_min - 1 does not.
    CHECK(ClopperPearsonUpper(r.k, *n_min, 1.0 - r.alpha) <= r.p);
    CHECK(ClopperPearsonUpper(r.k, *n_min - 1, 1.0 - r.alpha) > r.p);
  }
  // ln 0.05 / ln 0.999 is the k = 0 closed form of the Boost real value.
  CHECK(MinimumTrialsReal(0, 1e-3, 0.95) == Approx(std::log(0.05) / std::log(0.999)).epsilon(1e-10));
}

TEST_CASE("Episodes still needed assume no further failures and never go negative") {
  CHECK(EpisodesStillNeeded(0, 1000, 1e-3, 0.95).value() == 1995);
  CHECK(EpisodesStillNeeded(1, 4000, 1e-3, 0.95).value() == 742);
  CHECK(EpisodesStillNeeded(0, 2995, 1e-3, 0.95).value() == 0);
  CHECK(EpisodesStillNeeded(0, 50000, 1e-3, 0.95).value() == 0);
  // A bound of 0 can never be certified; a bound of 1 always is.
  CHECK_FALSE(EpisodesStillNeeded(0, 10, 0.0, 0.95).has_value());
  CHECK(EpisodesStillNeeded(3, 3, 1.0, 0.95).value() == 0);
  CHECK_THROWS_AS(EpisodesStillNeeded(5, 4, 0.01, 0.95), InputError);
  CHECK_THROWS_AS(ClopperPearsonUpper(1, 10, 1.0), InputError);
  CHECK_THROWS_AS(ClopperPearsonUpper(-1, 10, 0.95), InputError);
}

TEST_CASE("Two-sided Clopper-Pearson interval puts alpha/2 in each tail") {
  // Reference values: bisection on the exact binomial CDF in plain python3.
  const auto a = ClopperPearsonInterval(5, 100, 0.95);
  CHECK(a.lo == Approx(0.016431879182047082).epsilon(1e-9));
  CHECK(a.hi == Approx(0.11283491110546301).epsilon(1e-9));
  const auto b = ClopperPearsonInterval(3, 50, 0.95);
  CHECK(b.lo == Approx(0.012548587835335022).epsilon(1e-9));
  CHECK(b.hi == Approx(0.1654819466037735).epsilon(1e-9));
  const auto zero = ClopperPearsonInterval(0, 20, 0.95);
  CHECK(zero.lo == 0.0);
  CHECK(zero.hi == Approx(0.1684334709830853).epsilon(1e-9));
  const auto all = ClopperPearsonInterval(20, 20, 0.95);
  CHECK(all.lo == Approx(0.8315665290169136).epsilon(1e-9));
  CHECK(all.hi == 1.0);
  const auto none = ClopperPearsonInterval(0, 0, 0.95);
  CHECK(none.lo == 0.0);
  CHECK(none.hi == 1.0);
}

TEST_CASE("Fisher's exact test matches every docs/monitors.md §5.2 row") {
  const FisherRow rows[] = {
      {5, 100, 0, 100, 1164.0 / 39203.0, 1.0, 0.05938321047},
      {3, 1000, 0, 1000, 499.0 / 3998.0, 1.0, 0.2496248124},
      {10, 1000, 2, 1000, 0.01900562375, 0.9968982642, 0.03801124749},
      {1, 50, 1, 50, 149.0 / 198.0, 0.7525252525, 1.0},
      {8, 200, 2, 400, 0.003164192668, 0.9996812017, 0.003164192668},
      {0, 500, 4, 500, 1.0, 0.06212481288, 0.1242496258},
  };
  for (const auto& r : rows) {
    INFO("tonight " << r.k_new << "/" << r.n_new << ", baseline " << r.k_base << "/" << r.n_base);
    const FisherResult f = FisherExact(r.k_new, r.n_new, r.k_base, r.n_base);
    CHECK(f.p_greater == Approx(r.p_greater).epsilon(1e-8));
    CHECK(f.p_less == Approx(r.p_less).epsilon(1e-8));
    CHECK(f.p_two_sided == Approx(r.p_two).epsilon(1e-8));
  }
  // The printed decimals of the exact fractions.
  CHECK(FisherExact(5, 100, 0, 100).p_greater == Approx(0.02969160523).epsilon(1e-9));
  CHECK(FisherExact(3, 1000, 0, 1000).p_greater == Approx(0.1248124062).epsilon(1e-9));
  CHECK(FisherExact(1, 50, 1, 50).p_greater == Approx(0.7525252525).epsilon(1e-9));
}

TEST_CASE("Fisher's exact test edge cases") {
  // No failures anywhere: nothing to see.
  const auto none = FisherExact(0, 100, 0, 100);
  CHECK(none.p_greater == 1.0);
  CHECK(none.p_less == 1.0);
  CHECK(none.p_two_sided == Approx(1.0));
  // Everything failed on both sides: the support is one point.
  const auto all = FisherExact(5, 5, 100, 100);
  CHECK(all.p_greater == 1.0);
  CHECK(all.p_less == 1.0);
  CHECK(all.p_two_sided == Approx(1.0));
  // An empty side carries no evidence.
  CHECK(FisherExact(0, 0, 3, 100).p_greater == 1.0);
  CHECK(FisherExact(3, 100, 0, 0).p_greater == 1.0);
  // Swapping the sides swaps the one-sided tails.
  const auto ab = FisherExact(10, 1000, 2, 1000);
  const auto ba = FisherExact(2, 1000, 10, 1000);
  CHECK(ab.p_greater == Approx(ba.p_less).epsilon(1e-12));
  CHECK(ab.p_two_sided == Approx(ba.p_two_sided).epsilon(1e-12));
  // Large, lopsided counts stay in [0, 1] and tiny when the regression is gross.
  const auto big = FisherExact(400, 100000, 5, 100000);
  CHECK(big.p_greater < 1e-80);
  CHECK(big.p_greater >= 0.0);
  CHECK(big.p_less == Approx(1.0));
  CHECK_THROWS_AS(FisherExact(3, 2, 0, 10), InputError);
}

TEST_CASE("McNemar's exact test on discordant pairs") {
  // b = 8 newly failing, c = 1 newly passing: P(X >= 8 | 9, 1/2) = 10/512.
  const auto m = McNemarExact(8, 1);
  CHECK(m.p_greater == Approx(10.0 / 512.0).epsilon(1e-12));
  CHECK(m.p_two_sided == Approx(20.0 / 512.0).epsilon(1e-12));
  const auto even = McNemarExact(3, 3);
  CHECK(even.p_greater == Approx(42.0 / 64.0).epsilon(1e-12));
  CHECK(even.p_two_sided == 1.0);
  const auto nothing = McNemarExact(0, 0);
  CHECK(nothing.p_greater == 1.0);
  CHECK(nothing.p_two_sided == 1.0);
  CHECK(McNemarExact(0, 4).p_greater == 1.0);
  CHECK(McNemarExact(0, 4).p_two_sided == Approx(2.0 / 16.0).epsilon(1e-12));
}

TEST_CASE("Holm adjustment is step-down, monotone and capped at 1") {
  const auto adj = HolmAdjust({0.01, 0.04, 0.03});
  REQUIRE(adj.size() == 3);
  CHECK(adj[0] == Approx(0.03));
  CHECK(adj[1] == Approx(0.06));  // max(3·0.01, 2·0.03, 1·0.04)
  CHECK(adj[2] == Approx(0.06));
  const auto capped = HolmAdjust({0.5, 0.9});
  CHECK(capped[0] == 1.0);
  CHECK(capped[1] == 1.0);
  CHECK(HolmAdjust({}).empty());
  CHECK(HolmAdjust({0.02})[0] == Approx(0.02));
  CHECK_THROWS_AS(HolmAdjust({1.5}), InputError);
}

namespace {
/// P(W+ ≥ w) and P(W+ ≤ w) by enumerating all 2^n sign assignments of the given ranks.
std::pair<double, double> EnumeratedSignedRank(const std::vector<double>& ranks, double w) {
  const std::size_t n = ranks.size();
  double ge = 0.0, le = 0.0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (mask & (std::uint64_t{1} << i)) s += ranks[i];
    if (s >= w - 1e-9) ge += 1.0;
    if (s <= w + 1e-9) le += 1.0;
  }
  const double total = static_cast<double>(std::uint64_t{1} << n);
  return {ge / total, le / total};
}
}  // namespace

TEST_CASE("Wilcoxon signed-rank: worked values") {
  // All three positive: W+ = 6, the largest of 8 equally likely sums (R: wilcox.test(c(1,2,3),
  // alternative = "greater") gives p = 0.125).
  auto r = stats::WilcoxonSignedRank({1.0, 2.0, 3.0});
  CHECK(r.n == 3);
  CHECK(r.exact);
  CHECK(r.w_plus == 6.0);
  CHECK(r.p_greater == Approx(0.125).epsilon(1e-12));
  CHECK(r.p_two_sided == Approx(0.25).epsilon(1e-12));
  CHECK(r.median == 2.0);
  // {1, −2, 3, 4}: W+ = 1 + 3 + 4 = 8; sums ≥ 8 among the 16 subsets of {1, 2, 3, 4}: {1,3,4},
  // {2,3,4}, {1,2,3,4} → 3/16; sums ≤ 8: 14/16.
  r = stats::WilcoxonSignedRank({1.0, -2.0, 3.0, 4.0});
  CHECK(r.w_plus == 8.0);
  CHECK(r.p_greater == Approx(3.0 / 16.0).epsilon(1e-12));
  CHECK(r.p_two_sided == Approx(2.0 * 3.0 / 16.0).epsilon(1e-12));
  CHECK(r.median == 2.0);
  // Zeros are dropped from the ranks but stay in the median.
  r = stats::WilcoxonSignedRank({0.0, 0.0, 0.0, 5.0});
  CHECK(r.n == 1);
  CHECK(r.p_greater == Approx(0.5));
  CHECK(r.median == 0.0);
  // Nothing to test.
  r = stats::WilcoxonSignedRank({0.0, 0.0});
  CHECK(r.n == 0);
  CHECK(r.p_greater == 1.0);
  CHECK(r.p_two_sided == 1.0);
  // Ties: {1, 1, 1, −1}, average rank 2.5 each, W+ = 7.5; normal approximation with mean 5,
  // variance 4·5·9/24 − (4³ − 4)/48 = 6.25, continuity ½: z = (7.5 − 5 − 0.5)/2.5 = 0.8,
  // 1 − Φ(0.8) = 0.2118553986.
  r = stats::WilcoxonSignedRank({1.0, 1.0, 1.0, -1.0});
  CHECK_FALSE(r.exact);
  CHECK(r.w_plus == 7.5);
  CHECK(r.p_greater == Approx(0.2118553986).epsilon(1e-9));
  CHECK_THROWS_AS(stats::WilcoxonSignedRank({1.0, std::nan("")}), InputError);
}

TEST_CASE("Wilcoxon signed-rank: the exact distribution equals enumeration of the signs") {
  std::vector<double> d;
  for (int i = 1; i <= 12; ++i) d.push_back((i % 3 == 0 ? -1.0 : 1.0) * (0.37 * i + 0.01 * i * i));
  const auto r = stats::WilcoxonSignedRank(d);
  REQUIRE(r.exact);
  std::vector<double> ranks;
  for (int i = 1; i <= 12; ++i) ranks.push_back(i);  // |d| increases with i
  const auto [ge, le] = EnumeratedSignedRank(ranks, r.w_plus);
  CHECK(r.p_greater == Approx(ge).epsilon(1e-12));
  CHECK(r.p_two_sided == Approx(std::min(1.0, 2.0 * std::min(ge, le))).epsilon(1e-12));
  // With ties the approximation is used; the enumerated distribution of the tied ranks is
  // close to it at this size.
  std::vector<double> tied;
  for (int i = 0; i < 16; ++i) tied.push_back((i % 4 == 0 ? -1.0 : 1.0) * static_cast<double>(1 + i / 2));
  const auto t = stats::WilcoxonSignedRank(tied);
  REQUIRE_FALSE(t.exact);
  std::vector<double> tied_ranks;
  {
    std::vector<double> a;
    for (double x : tied) a.push_back(std::abs(x));
    for (double x : a) {
      double below = 0.0, equal = 0.0;
      for (double y : a) {
        below += y < x;
        equal += y == x;
      }
      tied_ranks.push_back(below + 0.5 * (equal + 1.0));
    }
  }
  const auto [tge, tle] = EnumeratedSignedRank(tied_ranks, t.w_plus);
  CHECK(t.p_greater == Approx(tge).margin(0.01));
  (void)tle;
}

TEST_CASE("Wilcoxon signed-rank: the normal approximation meets the exact value at n = 50") {
  std::vector<double> d;
  for (int i = 1; i <= 50; ++i) d.push_back((i % 5 == 0 || i % 7 == 0 ? -1.0 : 1.0) * (1.0 + 0.001 * i));
  const auto exact = stats::WilcoxonSignedRank(d, true);
  const auto approx = stats::WilcoxonSignedRank(d, false);
  REQUIRE(exact.exact);
  REQUIRE_FALSE(approx.exact);
  CHECK(exact.w_plus == approx.w_plus);
  CHECK(exact.p_greater < 0.05);  // mostly positive differences
  CHECK(approx.p_greater == Approx(exact.p_greater).margin(2e-3));
  CHECK(approx.p_two_sided == Approx(exact.p_two_sided).margin(4e-3));
}
