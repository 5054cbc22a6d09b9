#pragma once
/// Anytime-valid decisions on a failure probability (docs/monitors.md §5.4): a confidence
/// sequence that may be looked at after every batch of episodes without losing its guarantee.
///
/// The sequence is Robbins' beta-binomial mixture (H. Robbins, "Statistical methods related to
/// the law of the iterated logarithm", Ann. Math. Statist. 41, 1970; in the form of S. R.
/// Howard, A. Ramdas, J. McAuliffe, J. Sekhon, "Time-uniform, nonparametric, nonasymptotic
/// confidence sequences", Ann. Statist. 49, 2021, §3.2). After k failures in n episodes,
///
///   M_n(p) = B(a + k, b + n − k) / (B(a, b) · p^k · (1 − p)^(n − k)),
///
/// the ratio of the Beta(a, b)-mixture likelihood to the likelihood at p. For the true p, M_n(p)
/// is a non-negative martingale with M_0 = 1, so by Ville's inequality
/// P(there is an n with M_n(p) ≥ 1/α) ≤ α: the sets CS_n = {p : M_n(p) < 1/α} hold the true p
/// at every n at once with probability at least 1 − α. log M_n is convex in p and is at most 0 at
/// k/n, so CS_n is an interval containing k/n.
///
/// Decisions against an allowed probability p0, at level α = 1 − confidence:
///   meets         the upper end of the sequence (its running minimum) is ≤ p0;
///   fails         the lower end (its running maximum) is > p0;
///   inconclusive  neither, so far.
/// Whatever the stopping rule, P(meets | p > p0) ≤ α and P(fails | p ≤ p0) ≤ α.
///
/// The mixture's prior only moves where the sequence is tight, never its validity. It is
/// chosen before any data from the bound alone: Beta(1, (1 − p0)/p0), whose mean is p0, so
/// that the sequence is tightest around the rates the decision is about.
#include <cstdint>

namespace gaitproof {
namespace stats {

/// The three outcomes of a certification decision.
enum class Decision { kMeets, kFails, kInconclusive };

/// "meets", "fails", "inconclusive".
const char* DecisionName(Decision d);

/// A closed interval of probabilities.
struct RateInterval {
  double lo{0.0};
  double hi{1.0};
};

/// Robbins' beta-binomial mixture confidence sequence for a Bernoulli rate (see above).
class BetaBinomialSequence {
 public:
  /// `alpha` in (0, 1); prior Beta(a, b) with a, b > 0. InputError otherwise.
  BetaBinomialSequence(double alpha, double prior_a, double prior_b);
  /// The sequence for decisions about the allowed probability p0 in (0, 1): prior
  /// Beta(1, (1 − p0)/p0).
  static BetaBinomialSequence ForBound(double p0, double alpha);

  /// log M_n(p) after k failures in n episodes; p in [0, 1] (+inf where the likelihood is 0).
  double LogMixtureRatio(std::int64_t k, std::int64_t n, double p) const;
  /// CS_n after k failures in n episodes (0 ≤ k ≤ n): the closed hull of {p : M_n(p) < 1/α},
  /// to a relative precision of 1e-12. n = 0 gives [0, 1].
  RateInterval At(std::int64_t k, std::int64_t n) const;

  double alpha() const { return alpha_; }
  double prior_a() const { return a_; }
  double prior_b() const { return b_; }

 private:
  double alpha_, a_, b_, log_beta_ab_;
};

/// The decision an interval gives against the allowed probability p0.
Decision Decide(const RateInterval& cs, double p0);

/// One requirement followed look after look: the running intersection of the sequence, its
/// decision and the look at which it came (a decision, once made, stands).
class SequentialDecision {
 public:
  SequentialDecision(double p0, double alpha);
  /// A look after k failures in n episodes in all (n and k never decrease between looks).
  /// Returns the decision so far.
  Decision Look(std::int64_t k, std::int64_t n);

  Decision decision() const { return decision_; }
  const RateInterval& interval() const { return running_; }
  std::int64_t looks() const { return looks_; }
  /// Episodes at the look that decided (−1 while inconclusive).
  std::int64_t decided_at_n() const { return decided_at_n_; }
  double p0() const { return p0_; }
  const BetaBinomialSequence& sequence() const { return cs_; }
  /// Further failure-free episodes after which this sequence would say "meets" (the smallest
  /// m with the upper end of CS at (k, n + m) ≤ p0); −1 when no number suffices within 10^12.
  std::int64_t FailureFreeEpisodesToMeet(std::int64_t k, std::int64_t n) const;

 private:
  double p0_;
  BetaBinomialSequence cs_;
  RateInterval running_;
  Decision decision_{Decision::kInconclusive};
  std::int64_t looks_{0};
  std::int64_t decided_at_n_{-1};
  std::int64_t last_k_{0}, last_n_{0};
};

}  // namespace stats
}  // namespace gaitproof
