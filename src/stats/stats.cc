#include "stats/stats.h"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.h"

namespace gaitproof {
namespace stats {

namespace {

using Binomial = boost::math::binomial_distribution<double>;

void CheckCounts(std::int64_t k, std::int64_t n, const char* what) {
  if (n < 0 || k < 0 || k > n)
    throw InputError(std::string(what) + ": expected 0 <= k <= n, got k = " + std::to_string(k) +
                     ", n = " + std::to_string(n));
}

double AlphaOf(double confidence, const char* what) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw InputError(std::string(what) + ": expected a confidence in (0, 1), got " +
                     std::to_string(confidence));
  return 1.0 - confidence;
}

unsigned AsUnsigned(std::int64_t v, const char* what) {
  if (v < 0 || v > static_cast<std::int64_t>(std::numeric_limits<unsigned>::max()))
    throw InputError(std::string(what) + ": count out of range: " + std::to_string(v));
  return static_cast<unsigned>(v);
}

double Clamp01(double p) { return std::min(1.0, std::max(0.0, p)); }

}  // namespace

double ClopperPearsonUpper(std::int64_t k, std::int64_t n, double confidence) {
  CheckCounts(k, n, "Clopper-Pearson bound");
  const double alpha = AlphaOf(confidence, "Clopper-Pearson bound");
  if (n == 0 || k == n) return 1.0;
  return Binomial::find_upper_bound_on_p(static_cast<double>(n), static_cast<double>(k), alpha,
                                         Binomial::clopper_pearson_exact_interval);
}

double ClopperPearsonLower(std::int64_t k, std::int64_t n, double confidence) {
  CheckCounts(k, n, "Clopper-Pearson bound");
  const double alpha = AlphaOf(confidence, "Clopper-Pearson bound");
  if (n == 0 || k == 0) return 0.0;
  return Binomial::find_lower_bound_on_p(static_cast<double>(n), static_cast<double>(k), alpha,
                                         Binomial::clopper_pearson_exact_interval);
}

std::optional<std::int64_t> FailuresToExceed(std::int64_t n, double p, double confidence) {
  if (n <= 0 || !(p < 1.0)) return std::nullopt;
  if (!(ClopperPearsonLower(n, n, confidence) > p)) return std::nullopt;
  // The lower bound grows with k: bisect for the first k above p.
  std::int64_t below = 0, above = n;
  while (above - below > 1) {
    const std::int64_t mid = below + (above - below) / 2;
    (ClopperPearsonLower(mid, n, confidence) > p ? above : below) = mid;
  }
  return ClopperPearsonLower(below, n, confidence) > p ? below : above;
}

ProbabilityInterval ClopperPearsonInterval(std::int64_t k, std::int64_t n, double confidence) {
  CheckCounts(k, n, "Clopper-Pearson interval");
  const double half_alpha = 0.5 * AlphaOf(confidence, "Clopper-Pearson interval");
  ProbabilityInterval out;
  if (n == 0) return out;
  const double dn = static_cast<double>(n);
  const double dk = static_cast<double>(k);
  out.lo = k == 0 ? 0.0
                  : Binomial::find_lower_bound_on_p(dn, dk, half_alpha,
                                                    Binomial::clopper_pearson_exact_interval);
  out.hi = k == n ? 1.0
                  : Binomial::find_upper_bound_on_p(dn, dk, half_alpha,
                                                    Binomial::clopper_pearson_exact_interval);
  return out;
}

double BinomialCdf(std::int64_t k, std::int64_t n, double p) {
  CheckCounts(std::min(k, n), n, "binomial CDF");
  if (k >= n) return 1.0;
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  return boost::math::cdf(Binomial(static_cast<double>(n), p), static_cast<double>(k));
}

double MinimumTrialsReal(std::int64_t k, double p, double confidence) {
  if (k < 0) throw InputError("minimum trials: expected k >= 0, got " + std::to_string(k));
  const double alpha = AlphaOf(confidence, "minimum trials");
  if (!(p > 0.0 && p < 1.0))
    throw InputError("minimum trials: expected a target probability in (0, 1), got " +
                     std::to_string(p));
  return Binomial::find_minimum_number_of_trials(static_cast<double>(k), p, alpha);
}

std::optional<std::int64_t> MinimumTrials(std::int64_t k, double p, double confidence) {
  if (k < 0) throw InputError("minimum trials: expected k >= 0, got " + std::to_string(k));
  const double alpha = AlphaOf(confidence, "minimum trials");
  if (!(p > 0.0)) return std::nullopt;
  if (p >= 1.0) return k;
  const double real = MinimumTrialsReal(k, p, confidence);
  if (!std::isfinite(real) || real > 9.0e15) return std::nullopt;
  auto n = std::max<std::int64_t>(k + 1, static_cast<std::int64_t>(std::ceil(real)));
  // The real root is computed by an iterative inverse; settle the integer on the exact CDF so
  // that a root landing a hair off an integer cannot shift the answer by one.
  while (n > k + 1 && BinomialCdf(k, n - 1, p) <= alpha) --n;
  while (BinomialCdf(k, n, p) > alpha) ++n;
  return n;
}

std::optional<std::int64_t> EpisodesStillNeeded(std::int64_t k, std::int64_t n, double p,
                                                double confidence) {
  CheckCounts(k, n, "episodes still needed");
  const auto n_min = MinimumTrials(k, p, confidence);
  if (!n_min) return std::nullopt;
  return std::max<std::int64_t>(0, *n_min - n);
}

FisherResult FisherExact(std::int64_t k_new, std::int64_t n_new, std::int64_t k_base,
                         std::int64_t n_base) {
  CheckCounts(k_new, n_new, "Fisher's exact test (tonight)");
  CheckCounts(k_base, n_base, "Fisher's exact test (baseline)");
  const std::int64_t big_n = n_new + n_base;
  const std::int64_t big_k = k_new + k_base;
  FisherResult out;
  if (big_n == 0 || n_new == 0) return out;
  const unsigned r = AsUnsigned(big_k, "Fisher's exact test");
  const unsigned draws = AsUnsigned(n_new, "Fisher's exact test");
  const unsigned population = AsUnsigned(big_n, "Fisher's exact test");
  const boost::math::hypergeometric_distribution<double> h(r, draws, population);
  const std::int64_t lo = std::max<std::int64_t>(0, n_new - (big_n - big_k));
  const std::int64_t hi = std::min(big_k, n_new);
  const auto x = static_cast<unsigned>(k_new);
  out.p_greater = k_new <= lo ? 1.0 : Clamp01(boost::math::cdf(boost::math::complement(h, x - 1)));
  out.p_less = k_new >= hi ? 1.0 : Clamp01(boost::math::cdf(h, x));

  // Two-sided by R's rule. The pmf relative to P(X = k_new) follows from the ratio
  // P(x+1)/P(x) = (K−x)(n−x) / ((x+1)(N−K−n+x+1)), accumulated in logs: O(support) and free of
  // the cancellation a difference of CDFs would have.
  const double p_obs = boost::math::pdf(h, x);
  const double kk = static_cast<double>(big_k);
  const double nn = static_cast<double>(n_new);
  const double rest = static_cast<double>(big_n - big_k - n_new);
  double relative_sum = 1.0;  // the observed term itself
  constexpr double kRelErr = 1.0 + 1e-7;
  double log_ratio = 0.0;
  for (std::int64_t v = k_new; v < hi; ++v) {
    const double dv = static_cast<double>(v);
    log_ratio += std::log((kk - dv) * (nn - dv)) - std::log((dv + 1.0) * (rest + dv + 1.0));
    const double rel = std::exp(log_ratio);
    if (rel <= kRelErr) relative_sum += rel;
  }
  log_ratio = 0.0;
  for (std::int64_t v = k_new; v > lo; --v) {
    const double dv = static_cast<double>(v);
    // P(v−1)/P(v) is the inverse of the forward ratio at v−1.
    log_ratio += std::log(dv * (rest + dv)) - std::log((kk - dv + 1.0) * (nn - dv + 1.0));
    const double rel = std::exp(log_ratio);
    if (rel <= kRelErr) relative_sum += rel;
  }
  out.p_two_sided = Clamp01(p_obs * relative_sum);
  return out;
}

McNemarResult McNemarExact(std::int64_t fail_now_passed_before,
                           std::int64_t pass_now_failed_before) {
  if (fail_now_passed_before < 0 || pass_now_failed_before < 0)
    throw InputError("McNemar's exact test: expected non-negative discordant counts");
  McNemarResult out;
  out.b = fail_now_passed_before;
  out.c = pass_now_failed_before;
  const std::int64_t m = out.b + out.c;
  if (m == 0) return out;
  const Binomial bin(static_cast<double>(m), 0.5);
  const double db = static_cast<double>(out.b);
  out.p_greater = out.b == 0 ? 1.0 : Clamp01(boost::math::cdf(boost::math::complement(bin, db - 1.0)));
  const double p_less = Clamp01(boost::math::cdf(bin, db));
  out.p_two_sided = std::min(1.0, 2.0 * std::min(out.p_greater, p_less));
  return out;
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences, bool allow_exact) {
  WilcoxonResult out;
  std::vector<double> all;
  std::vector<double> nz;
  for (double d : differences) {
    if (!std::isfinite(d)) throw InputError("Wilcoxon's signed-rank test: expected finite differences");
    all.push_back(d);
    if (d != 0.0) nz.push_back(d);
  }
  if (!all.empty()) {
    std::sort(all.begin(), all.end());
    const std::size_t m = all.size();
    out.median = m % 2 ? all[m / 2] : 0.5 * (all[m / 2 - 1] + all[m / 2]);
  }
  const std::size_t n = nz.size();
  out.n = static_cast<std::int64_t>(n);
  if (n == 0) return out;
  // Average ranks of |d|.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(nz[a]) < std::abs(nz[b]); });
  std::vector<double> rank(n, 0.0);
  double tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(nz[order[j + 1]]) == std::abs(nz[order[i]])) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;  // ranks i+1 .. j+1, averaged
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = r;
    const double t = static_cast<double>(j - i + 1);
    if (j > i) ties = true;
    tie_term += t * t * t - t;
    i = j + 1;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (nz[i] > 0.0) out.w_plus += rank[i];
  double p_less = 1.0;
  if (allow_exact && !ties && out.n <= kWilcoxonExactMax) {
    // Number of subsets of {1..n} with each rank sum: the null distribution of W+ times 2^n.
    const std::size_t max_sum = n * (n + 1) / 2;
    std::vector<double> count(max_sum + 1, 0.0);
    count[0] = 1.0;
    for (std::size_t r = 1; r <= n; ++r)
      for (std::size_t s = max_sum; s >= r; --s) count[s] += count[s - r];
    const double total = std::ldexp(1.0, static_cast<int>(n));
    const std::size_t w = static_cast<std::size_t>(std::llround(out.w_plus));
    double ge = 0.0, le = 0.0;
    for (std::size_t s = 0; s <= max_sum; ++s) {
      if (s >= w) ge += count[s];
      if (s <= w) le += count[s];
    }
    out.exact = true;
    out.p_greater = Clamp01(ge / total);
    p_less = Clamp01(le / total);
  } else {
    const double nn = static_cast<double>(n);
    const double mean = nn * (nn + 1.0) / 4.0;
    const double var = nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - tie_term / 48.0;
    if (var <= 0.0) return out;  // every |d| tied and n = 1: no information
    const double sd = std::sqrt(var);
    const boost::math::normal_distribution<double> z01(0.0, 1.0);
    out.p_greater = Clamp01(boost::math::cdf(boost::math::complement(z01, (out.w_plus - mean - 0.5) / sd)));
    p_less = Clamp01(boost::math::cdf(z01, (out.w_plus - mean + 0.5) / sd));
  }
  out.p_two_sided = std::min(1.0, 2.0 * std::min(out.p_greater, p_less));
  return out;
}

std::vector<double> HolmAdjust(const std::vector<double>& p_values) {
  const std::size_t m = p_values.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m, 1.0);
  double running = 0.0;
  for (std::size_t rank = 0; rank < m; ++rank) {
    const double p = p_values[order[rank]];
    if (!(p >= 0.0 && p <= 1.0))
      throw InputError("Holm adjustment: expected p-values in [0, 1], got " + std::to_string(p));
    running = std::max(running, std::min(1.0, static_cast<double>(m - rank) * p));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

}  // namespace stats
}  // namespace gaitproof
