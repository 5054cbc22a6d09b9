#include "stats/sequential.h"

#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace gaitproof {
namespace stats {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// The smallest and largest probabilities the bisections look at: far beyond any bound a
/// certification states, and inside what a double resolves next to 0 and 1.
constexpr double kMinRate = 1e-300;
constexpr double kMaxRate = 1.0 - 1e-16;
constexpr int kBisections = 200;
/// The bisections stop when the ends are known to this relative precision.
constexpr double kLogPrecision = 1e-12;
constexpr std::int64_t kMaxEpisodes = 1000000000000;  // 10^12

double LogBeta(double x, double y) {
  return boost::math::lgamma(x) + boost::math::lgamma(y) - boost::math::lgamma(x + y);
}

}  // namespace

const char* DecisionName(Decision d) {
  switch (d) {
    case Decision::kMeets: return "meets";
    case Decision::kFails: return "fails";
    case Decision::kInconclusive: return "inconclusive";
  }
  return "inconclusive";
}

BetaBinomialSequence::BetaBinomialSequence(double alpha, double prior_a, double prior_b)
    : alpha_(alpha), a_(prior_a), b_(prior_b) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw InputError("confidence sequence: alpha must be in (0, 1)");
  if (!(prior_a > 0.0 && prior_b > 0.0 && std::isfinite(prior_a) && std::isfinite(prior_b)))
    throw InputError("confidence sequence: the Beta prior's parameters must be positive and finite");
  log_beta_ab_ = LogBeta(a_, b_);
}

BetaBinomialSequence BetaBinomialSequence::ForBound(double p0, double alpha) {
  if (!(p0 > 0.0 && p0 < 1.0)) throw InputError("confidence sequence: the allowed probability must be in (0, 1)");
  return BetaBinomialSequence(alpha, 1.0, (1.0 - p0) / p0);
}

double BetaBinomialSequence::LogMixtureRatio(std::int64_t k, std::int64_t n, double p) const {
  const double kk = static_cast<double>(k), nk = static_cast<double>(n - k);
  double log_lik = 0.0;  // log p^k (1 − p)^(n − k), with 0 log 0 = 0
  if (k > 0) log_lik += p > 0.0 ? kk * std::log(p) : -kInf;
  if (n - k > 0) log_lik += p < 1.0 ? nk * std::log1p(-p) : -kInf;
  if (log_lik == -kInf) return kInf;
  return LogBeta(a_ + kk, b_ + nk) - log_beta_ab_ - log_lik;
}

RateInterval BetaBinomialSequence::At(std::int64_t k, std::int64_t n) const {
  if (k < 0 || n < 0 || k > n) throw InputError("confidence sequence: expected 0 <= k <= n");
  if (n == 0) return {0.0, 1.0};
  const double threshold = std::log(1.0 / alpha_);
  const double kk = static_cast<double>(k), nk = static_cast<double>(n - k);
  const double log_marginal = LogBeta(a_ + kk, b_ + nk) - log_beta_ab_;
  // log M at p = exp(t): decreasing in t below t̂ = log(k/n), increasing above it.
  auto f = [&](double t) {
    const double p = std::exp(t);
    return log_marginal - (k > 0 ? kk * t : 0.0) - (n - k > 0 ? nk * std::log1p(-p) : 0.0);
  };
  const double p_hat = kk / static_cast<double>(n);
  const double t_hat = std::log(std::clamp(p_hat, kMinRate, kMaxRate));
  RateInterval cs{0.0, 1.0};
  if (k > 0) {
    double inside = t_hat, outside = std::log(kMinRate);
    if (f(outside) < threshold) {
      cs.lo = 0.0;
    } else {
      for (int i = 0; i < kBisections && inside - outside > kLogPrecision; ++i) {
        const double mid = 0.5 * (inside + outside);
        (f(mid) < threshold ? inside : outside) = mid;
      }
      cs.lo = std::exp(outside);
    }
  }
  if (k < n) {
    double inside = t_hat, outside = std::log(kMaxRate);
    if (f(outside) < threshold) {
      cs.hi = 1.0;
    } else {
      for (int i = 0; i < kBisections && outside - inside > kLogPrecision; ++i) {
        const double mid = 0.5 * (inside + outside);
        (f(mid) < threshold ? inside : outside) = mid;
      }
      cs.hi = std::exp(outside);
    }
  }
  return cs;
}

Decision Decide(const RateInterval& cs, double p0) {
  if (cs.hi <= p0) return Decision::kMeets;
  if (cs.lo > p0) return Decision::kFails;
  return Decision::kInconclusive;
}

SequentialDecision::SequentialDecision(double p0, double alpha)
    : p0_(p0), cs_(BetaBinomialSequence::ForBound(p0, alpha)) {}

Decision SequentialDecision::Look(std::int64_t k, std::int64_t n) {
  if (k < last_k_ || n < last_n_ || k - last_k_ > n - last_n_)
    throw InputError("sequential decision: looks must not lose episodes or failures");
  last_k_ = k;
  last_n_ = n;
  ++looks_;
  const RateInterval now = cs_.At(k, n);
  running_.lo = std::max(running_.lo, now.lo);
  running_.hi = std::min(running_.hi, now.hi);
  if (decision_ == Decision::kInconclusive) {
    decision_ = Decide(running_, p0_);
    if (decision_ != Decision::kInconclusive) decided_at_n_ = n;
  }
  return decision_;
}

std::int64_t SequentialDecision::FailureFreeEpisodesToMeet(std::int64_t k, std::int64_t n) const {
  auto meets = [&](std::int64_t m) { return cs_.At(k, n + m).hi <= p0_; };
  if (meets(0)) return 0;
  std::int64_t bad = 0, good = 1;
  while (!meets(good)) {
    bad = good;
    if (good > kMaxEpisodes / 2) return -1;
    good *= 2;
  }
  while (good - bad > 1) {
    const std::int64_t mid = bad + (good - bad) / 2;
    (meets(mid) ? good : bad) = mid;
  }
  return good;
}

}  // namespace stats
}  // namespace gaitproof
