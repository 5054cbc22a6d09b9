#pragma once
/// Certification and comparison statistics (docs/monitors.md §5), on Boost.Math.
///
/// * One-sided exact Clopper-Pearson upper bound on a failure probability from k failures in
///   n independent episodes (§5.1): p_U solves P(X ≤ k | n, p_U) = α with α = 1 − confidence;
///   p_U = 1 for k = n. Wilson is never used (anti-conservative at k = 0).
/// * The minimum number of episodes that meets a bound with k failures (§5.1, the ceiling of
///   Boost's real-valued `find_minimum_number_of_trials`, checked against the exact CDF).
/// * Two-sided Clopper-Pearson intervals for confidence bands (α/2 in each tail).
/// * Fisher's exact test on two failure counts (§5.2): one-sided "tonight worse" p_> (the gate),
///   its mirror p_<, and the two-sided p-value by R's `fisher.test` rule.
/// * McNemar's exact test on paired discordant episodes (§5.2).
/// * Holm's step-down adjustment for a family of p-values.
/// * Wilcoxon's signed-rank test on paired differences (per-episode margins and times in
///   violation): exact for small samples without ties, normal approximation otherwise.
///
/// All counts are episodes; all probabilities are in [0, 1]. Bad arguments (k > n, a
/// confidence outside (0, 1)) throw InputError.
#include <cstdint>
#include <optional>
#include <vector>

namespace gaitproof {
namespace stats {

/// A closed probability interval [lo, hi].
struct ProbabilityInterval {
  double lo{0.0};
  double hi{1.0};
};

/// One-sided exact Clopper-Pearson upper bound on p from `k` failures in `n` trials at one-sided
/// `confidence` (e.g. 0.95 → α = 0.05). n = 0 gives 1 (nothing is known).
double ClopperPearsonUpper(std::int64_t k, std::int64_t n, double confidence);

/// One-sided exact Clopper-Pearson lower bound on p from `k` failures in `n` trials at one-sided
/// `confidence`: p_L solves P(X ≥ k | n, p_L) = α. k = 0 (or n = 0) gives 0.
double ClopperPearsonLower(std::int64_t k, std::int64_t n, double confidence);

/// The fewest failures in `n` trials whose one-sided lower bound exceeds p (the count at which a
/// fixed-n certification says "fails"); nullopt when even k = n does not (or n = 0, p ≥ 1).
std::optional<std::int64_t> FailuresToExceed(std::int64_t n, double p, double confidence);

/// Two-sided exact Clopper-Pearson interval at `confidence` (α/2 per tail). n = 0 gives [0, 1].
ProbabilityInterval ClopperPearsonInterval(std::int64_t k, std::int64_t n, double confidence);

/// Boost's real-valued n solving P(X ≤ k | n, p) = α, α = 1 − confidence (docs/monitors.md
/// §5.1, "Boost real" column). Requires 0 < p < 1.
double MinimumTrialsReal(std::int64_t k, double p, double confidence);

/// The smallest integer n with P(X ≤ k | n, p) ≤ α, i.e. the fewest episodes in which k failures
/// still give a one-sided Clopper-Pearson bound ≤ p. Returns nullopt when no n exists (p ≤ 0);
/// p ≥ 1 needs only n = k trials.
std::optional<std::int64_t> MinimumTrials(std::int64_t k, double p, double confidence);

/// Further failure-free episodes needed after k failures in n for the bound to reach p:
/// max(0, MinimumTrials(k, p) − n). A lower bound on the real need (it assumes no further
/// failures). nullopt when no number of episodes suffices (p ≤ 0).
std::optional<std::int64_t> EpisodesStillNeeded(std::int64_t k, std::int64_t n, double p,
                                                double confidence);

/// P(X ≤ k | n, p) for X ~ Binomial(n, p) (used to check bounds and trial counts).
double BinomialCdf(std::int64_t k, std::int64_t n, double p);

/// Fisher's exact test on tonight k_new/n_new against baseline k_base/n_base. Under H0 (one
/// common rate) and conditional on K = k_new + k_base, k_new ~ Hypergeometric(N, K, n_new).
struct FisherResult {
  double p_greater{1.0};   ///< P(X ≥ k_new): small when tonight fails more often (the gate)
  double p_less{1.0};      ///< P(X ≤ k_new): small when tonight fails less often
  double p_two_sided{1.0}; ///< Σ P(X = x) over x with P(X = x) ≤ P(X = k_new)·(1 + 1e-7)
};
FisherResult FisherExact(std::int64_t k_new, std::int64_t n_new, std::int64_t k_base,
                         std::int64_t n_base);

/// McNemar's exact test on paired episodes: `fail_now_passed_before` (b) and
/// `pass_now_failed_before` (c) discordant pairs; under H0, b ~ Binomial(b + c, ½).
struct McNemarResult {
  std::int64_t b{0};
  std::int64_t c{0};
  double p_greater{1.0};    ///< P(X ≥ b): small when tonight newly fails more often
  double p_two_sided{1.0};  ///< min(1, 2·min(P(X ≥ b), P(X ≤ b)))
};
McNemarResult McNemarExact(std::int64_t fail_now_passed_before,
                           std::int64_t pass_now_failed_before);

/// Wilcoxon's signed-rank test of "the paired differences d_i tend to be positive". Zero
/// differences are dropped (Wilcoxon's rule), |d| is ranked with average ranks for ties and W+
/// is the rank sum of the positive d. With at most `kWilcoxonExactMax` non-zero differences
/// and no ties the null distribution of W+ is enumerated exactly (each sign ±1 with
/// probability ½, as R's `wilcox.test(exact = TRUE)`); otherwise W+ is approximately normal
/// with mean n(n+1)/4, variance n(n+1)(2n+1)/24 − Σ(t³ − t)/48 over tie groups of size t, and
/// a continuity correction of ½. Non-finite differences throw InputError.
struct WilcoxonResult {
  std::int64_t n{0};         ///< non-zero differences
  double w_plus{0.0};        ///< rank sum of the positive differences
  double median{0.0};        ///< median of all differences, zeros included (0 for none)
  bool exact{false};
  double p_greater{1.0};     ///< P(W+ ≥ w_plus): small when the differences are positive
  double p_two_sided{1.0};   ///< min(1, 2·min(P(W+ ≥ w), P(W+ ≤ w)))
};
constexpr std::int64_t kWilcoxonExactMax = 50;
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences, bool allow_exact = true);

/// Holm's step-down adjusted p-values (same order as the input), each in [0, 1]. Rejecting
/// every hypothesis with adjusted p ≤ α controls the family-wise error rate at α.
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

}  // namespace stats
}  // namespace gaitproof
