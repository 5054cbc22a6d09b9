// The OpenTURNS side of rare-event estimation (analysis/estimate.h): subset simulation, NAIS and
// plain Monte Carlo of P(g(U) < 0) in standard normal space, with g evaluated in whole batches.
#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <memory>

#include <openturns/ComposedDistribution.hxx>
#include <openturns/CompositeRandomVector.hxx>
#include <openturns/EvaluationImplementation.hxx>
#include <openturns/Function.hxx>
#include <openturns/Less.hxx>
#include <openturns/Log.hxx>
#include <openturns/NAIS.hxx>
#include <openturns/NAISResult.hxx>
#include <openturns/Normal.hxx>
#include <openturns/RandomGenerator.hxx>
#include <openturns/ResourceMap.hxx>
#include <openturns/SubsetSampling.hxx>
#include <openturns/TBB.hxx>
#include <openturns/ThresholdEvent.hxx>

#include "analysis/estimate.h"
#include "core/error.h"
#include "stats/stats.h"

namespace gaitproof {

namespace {

/// Thrown by the limit state when the next batch would exceed the budget or a stop was asked
/// for; caught around the algorithm's run.
struct BudgetSpent {};

/// What the evaluations have seen, shared between the OpenTURNS function (copied by value
/// inside the library) and the caller.
struct Ledger {
  std::int64_t evaluations{0};
  std::int64_t failures{0};
  std::int64_t budget{0};
  std::vector<std::int64_t> batch_sizes;
  const BatchLimitState* g{nullptr};
  const std::function<bool()>* stop{nullptr};
  bool stopped{false};
};

class BatchEvaluation : public OT::EvaluationImplementation {
 public:
  BatchEvaluation(std::size_t n, std::shared_ptr<Ledger> ledger) : n_(n), ledger_(std::move(ledger)) {}
  BatchEvaluation* clone() const override { return new BatchEvaluation(*this); }
  OT::UnsignedInteger getInputDimension() const override { return n_; }
  OT::UnsignedInteger getOutputDimension() const override { return 1; }
  OT::Point operator()(const OT::Point& x) const override {
    OT::Sample s(1, x);
    return (*this)(s)[0];
  }
  OT::Sample operator()(const OT::Sample& xs) const override {
    Ledger& L = *ledger_;
    const auto m = static_cast<std::int64_t>(xs.getSize());
    if (L.stopped || L.evaluations + m > L.budget || (L.stop && *L.stop && (*L.stop)())) {
      L.stopped = true;
      throw BudgetSpent{};
    }
    std::vector<std::vector<double>> pts(static_cast<std::size_t>(m), std::vector<double>(n_));
    for (std::int64_t i = 0; i < m; ++i)
      for (std::size_t d = 0; d < n_; ++d) pts[static_cast<std::size_t>(i)][d] = xs(static_cast<OT::UnsignedInteger>(i), d);
    const std::vector<double> y = (*L.g)(pts);
    GP_CHECK(static_cast<std::int64_t>(y.size()) == m, "limit state returned " << y.size() << " values for " << m << " points");
    OT::Sample out(static_cast<OT::UnsignedInteger>(m), 1);
    for (std::int64_t i = 0; i < m; ++i) {
      // A non-finite value would stall the quantile steps: NaN counts as failed (the episode did
      // not give a verdict), +inf as far from failure.
      double v = y[static_cast<std::size_t>(i)];
      if (std::isnan(v)) v = -1e300;
      v = std::clamp(v, -1e300, 1e300);
      out(static_cast<OT::UnsignedInteger>(i), 0) = v;
      if (v < 0.0) ++L.failures;
    }
    L.evaluations += m;
    L.batch_sizes.push_back(m);
    return out;
  }

 private:
  std::size_t n_;
  std::shared_ptr<Ledger> ledger_;
};

[[noreturn]] void Bad(const std::string& option, const std::string& what) {
  throw InputError("estimate: " + option + ": " + what);
}

double Z(double confidence) {
  return boost::math::quantile(boost::math::normal(), 0.5 + confidence / 2.0);
}

/// The interval of a positive estimator with coefficient of variation `cov`, on the log scale
/// (p·exp(±z·σ), σ² = ln(1 + cov²)): the subset and importance-sampling estimators are skewed
/// to the right at small sample counts, and an interval on p itself reaches below 0.
std::pair<double, double> LogNormalInterval(double p, double cov, double confidence) {
  if (!(p > 0.0) || !std::isfinite(cov)) return {0.0, 1.0};
  const double s = std::sqrt(std::log1p(cov * cov));
  const double z = Z(confidence);
  return {p * std::exp(-z * s), std::min(1.0, p * std::exp(z * s))};
}

}  // namespace

nlohmann::json RareEventEstimate::ToJson() const {
  auto fin = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"method", method},
                      {"probability", fin(probability)},
                      {"coefficient_of_variation", fin(cov)},
                      {"coefficient_of_variation_correlated_levels", fin(cov_upper)},
                      {"interval", {{"lo", fin(lo)}, {"hi", fin(hi)}, {"confidence", confidence}, {"definition", interval}}},
                      {"effective_sample_size", fin(ess)},
                      {"episodes", evaluations},
                      {"failures", failures},
                      {"plain_mc_episodes_for_same_cov", fin(mc_equivalent)},
                      {"plain_mc_episodes_for_same_cov_correlated_levels", fin(mc_equivalent_correlated)},
                      {"converged", converged}};
  if (!note.empty()) j["note"] = note;
  if (!level_thresholds.empty()) j["level_thresholds"] = level_thresholds;
  if (!level_probabilities.empty()) j["level_probabilities"] = level_probabilities;
  if (!level_gamma.empty()) j["level_gamma"] = level_gamma;
  return j;
}

void CheckRareEventSettings(const RareEventSettings& s) {
  if (s.method != "subset" && s.method != "nais" && s.method != "mc")
    Bad("--method", "expected subset, nais or mc, got '" + s.method + "'");
  if (s.budget < 1) Bad("--budget", "expected at least 1 episode, got " + std::to_string(s.budget));
  if (s.per_level < 2) Bad("--per-level", "expected at least 2 samples per level, got " + std::to_string(s.per_level));
  if (s.method != "mc" && s.per_level > s.budget)
    Bad("--per-level", std::to_string(s.per_level) + " samples per level exceed the budget of " + std::to_string(s.budget));
  if (s.method != "mc" && !(s.p0 > 0.0 && s.p0 < 0.5))
    Bad("--p0", "expected a level probability in (0, 0.5), got " + std::to_string(s.p0));
  if (s.method == "subset") {
    // Each level is 1/p0 steps of p0·N chains: both must be whole numbers.
    const double inv = 1.0 / s.p0, seeds = s.p0 * static_cast<double>(s.per_level);
    if (std::abs(inv - std::round(inv)) > 1e-9 || std::abs(seeds - std::round(seeds)) > 1e-9 * seeds || seeds < 1.0)
      Bad("--p0", "subset simulation needs 1/p0 and p0 x per-level to be whole numbers (e.g. p0 0.1 with --per-level "
                  "1000), got p0 " + std::to_string(s.p0) + " with --per-level " + std::to_string(s.per_level));
  }
  if (!(s.confidence > 0.0 && s.confidence < 1.0)) Bad("--confidence", "expected a level in (0, 1)");
}

namespace {

/// Plain Monte Carlo: blocks of per_level standard normal points from OpenTURNS' generator; the
/// exact Clopper-Pearson interval on the count.
RareEventEstimate PlainMonteCarlo(const OT::Normal& input, const OT::Function& f, const Ledger& ledger,
                                  const RareEventSettings& s, RareEventEstimate r) {
  try {
    while (ledger.evaluations < s.budget) {
      const std::int64_t m = std::min(s.per_level, s.budget - ledger.evaluations);
      f(input.getSample(static_cast<OT::UnsignedInteger>(m)));
    }
  } catch (const BudgetSpent&) {
    r.converged = false;
    r.note = "stopped after " + std::to_string(ledger.evaluations) + " of " + std::to_string(s.budget) + " episodes";
  }
  const double N = static_cast<double>(ledger.evaluations);
  r.evaluations = ledger.evaluations;
  r.failures = ledger.failures;
  r.probability = N > 0 ? static_cast<double>(r.failures) / N : 0.0;
  r.cov = r.failures > 0 ? std::sqrt((1.0 - r.probability) / (r.probability * N)) : std::numeric_limits<double>::infinity();
  const stats::ProbabilityInterval ci = stats::ClopperPearsonInterval(r.failures, ledger.evaluations, s.confidence);
  r.lo = ci.lo;
  r.hi = ci.hi;
  r.interval = "Clopper-Pearson exact binomial interval on the failure count";
  r.ess = N;
  r.mc_equivalent = N;
  return r;
}

/// Runs an algorithm; the budget or a stop ends it early (BudgetSpent, from the limit state).
void RunGuarded(OT::EventSimulation& algo, const Ledger& ledger, RareEventEstimate& r) {
  try {
    algo.run();
  } catch (const BudgetSpent&) {
    r.converged = false;
  }
  r.evaluations = ledger.evaluations;
  r.failures = ledger.failures;
}

/// Why the levels stopped short of the failure domain, from their thresholds.
std::string UnfinishedLevelsNote(const std::vector<double>& thresholds) {
  std::string note = "the budget (or a stop) ended the levels before the failure domain was reached: no estimate";
  const std::size_t L = thresholds.size();
  if (L >= 3) {
    // Thresholds that stopped falling: the robustness may have a positive minimum over the
    // whole input space (no failure there at all), or a plateau the levels cannot descend.
    const double a = thresholds[L - 3], b = thresholds[L - 1];
    note += "; the level thresholds went from " + std::to_string(thresholds.front()) + " to " + std::to_string(b) +
            " in " + std::to_string(L) + " levels" +
            (a - b < 0.01 * std::max(std::abs(a), 1e-12)
                 ? ", and barely moved over the last three: the robustness may be bounded away from 0 over the "
                   "whole input distribution, or flat (a plateau the levels cannot descend)"
                 : "");
  }
  return note;
}

/// Subset simulation; false when the budget or a stop ended it (r then holds the note).
bool RunSubset(const OT::ThresholdEvent& event, const Ledger& ledger, const RareEventSettings& s,
               RareEventEstimate& r) {
  OT::SubsetSampling algo(event);
  algo.setConditionalProbability(s.p0);
  // A batch is one step of every Markov chain: p0·N points (the number of seeds), 1/p0
  // batches per level. OpenTURNS moves point k of a level from point k - p0·N and writes the
  // moves back only after the block holding them is evaluated, so a block larger than the
  // number of seeds would restart each chain from its seed at every step: the level would be
  // one-step children of the seeds, not chains (tests/analysis/estimate_test.cc measures it).
  const auto seeds = static_cast<OT::UnsignedInteger>(
      s.subset_block > 0 ? s.subset_block : std::llround(s.p0 * static_cast<double>(s.per_level)));
  algo.setMaximumOuterSampling(static_cast<OT::UnsignedInteger>(s.per_level) / seeds);
  algo.setBlockSize(seeds);
  algo.setKeepEventSample(false);
  RunGuarded(algo, ledger, r);
  if (!r.converged) {
    for (double t : algo.getThresholdPerStep()) r.level_thresholds.push_back(t);
    r.note = UnfinishedLevelsNote(r.level_thresholds);
    r.probability = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  const OT::ProbabilitySimulationResult res = algo.getResult();
  r.probability = res.getProbabilityEstimate();
  r.cov = res.getCoefficientOfVariation();
  for (double t : algo.getThresholdPerStep()) r.level_thresholds.push_back(t);
  for (double p : algo.getProbabilityEstimatePerStep()) r.level_probabilities.push_back(p);
  for (double gm : algo.getGammaPerStep()) r.level_gamma.push_back(gm);
  // OpenTURNS' CoV is Au and Beck's with the levels taken as uncorrelated: sqrt(sum of d_k²),
  // d_k² = (1 + γ_k)(1 - p_k)/(p_k N), p_k the conditional probability of level k. The levels
  // are correlated (each level's seeds come from the one before), and that CoV runs low: on a
  // linear limit state at 1e-4 in 10 dimensions 87 of 100 intervals covered the truth. The
  // interval uses Au and Beck's other bound, fully correlated levels: sum of d_k.
  double upper = 0.0, previous = 1.0;
  for (std::size_t k = 0; k < r.level_probabilities.size(); ++k) {
    const double pk = r.level_probabilities[k] / previous;
    previous = r.level_probabilities[k];
    const double gk = k < r.level_gamma.size() ? r.level_gamma[k] : 0.0;
    if (pk > 0.0) upper += std::sqrt(std::max(0.0, (1.0 + gk) * (1.0 - pk) / (pk * static_cast<double>(s.per_level))));
  }
  r.cov_upper = upper;
  return true;
}

/// NAIS; false when the budget or a stop ended it (r then holds the note).
bool RunNais(const OT::ThresholdEvent& event, const OT::Normal& input, std::size_t n, const Ledger& ledger,
             const RareEventSettings& s, RareEventEstimate& r) {
  if (n > 10)
    r.note = "NAIS in OpenTURNS 1.20 is unreliable beyond about 10 dimensions (measured on a linear limit state at "
             "p = 1e-5 in 30 dimensions: 60 % too low, 3 of 20 intervals covering); prefer subset here";
  OT::NAIS algo(event, s.p0);
  algo.setMaximumOuterSampling(1);
  algo.setBlockSize(static_cast<OT::UnsignedInteger>(s.per_level));
  RunGuarded(algo, ledger, r);
  if (!r.converged) {
    r.note = "the budget (or a stop) ended the iterations before the failure domain was reached: no estimate" +
             (r.note.empty() ? std::string() : "; " + r.note);
    r.probability = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  const OT::NAISResult res = algo.getResult();
  r.probability = res.getProbabilityEstimate();
  r.cov = res.getCoefficientOfVariation();
  // NAISResult::getWeights() holds the weights of the adaptation step before the last in
  // 1.20, so the final sample's importance weights are recomputed: w = 1{g < 0} f(u) / h(u),
  // f the standard normal input, h the last auxiliary density.
  const OT::Sample xs = res.getAuxiliaryInputSample();
  const OT::Sample ys = res.getAuxiliaryOutputSample();
  const OT::Sample lf = input.computeLogPDF(xs);
  const OT::Sample lh = res.getAuxiliaryDistribution().computeLogPDF(xs);
  double sw = 0.0, sw2 = 0.0;
  for (OT::UnsignedInteger i = 0; i < xs.getSize(); ++i) {
    if (!(ys(i, 0) < 0.0)) continue;
    const double w = std::exp(lf(i, 0) - lh(i, 0));
    sw += w;
    sw2 += w * w;
  }
  r.ess = sw2 > 0.0 ? sw * sw / sw2 : 0.0;
  return true;
}

/// The plain-MC equivalents and the interval of a converged subset or NAIS estimate.
void ConcludeEstimate(const RareEventSettings& s, RareEventEstimate& r) {
  if (r.probability > 0.0 && std::isfinite(r.cov) && r.cov > 0.0) {
    r.mc_equivalent = (1.0 - r.probability) / (r.probability * r.cov * r.cov);
    if (s.method == "subset") r.ess = r.mc_equivalent;
  }
  if (s.method == "subset" && r.probability > 0.0 && std::isfinite(r.cov_upper) && r.cov_upper > 0.0)
    r.mc_equivalent_correlated = (1.0 - r.probability) / (r.probability * r.cov_upper * r.cov_upper);
  std::tie(r.lo, r.hi) = LogNormalInterval(r.probability, s.method == "subset" ? r.cov_upper : r.cov, s.confidence);
  r.interval = s.method == "subset"
                   ? "log-normal interval p·exp(±z·sqrt(ln(1+CoV²))) with Au and Beck's CoV for fully correlated "
                     "levels (the sum of the levels' CoVs, chain correlation included)"
                   : "log-normal interval p·exp(±z·sqrt(ln(1+CoV²))) from OpenTURNS' importance-sampling "
                     "coefficient of variation";
}

}  // namespace

RareEventEstimate EstimateInStandardSpace(std::size_t n, const RareEventSettings& s, const BatchLimitState& g,
                                          const std::function<bool()>& stop) {
  CheckRareEventSettings(s);
  if (n == 0) Bad("campaign", "nothing random to estimate over");

  auto ledger = std::make_shared<Ledger>();
  ledger->budget = s.budget;
  ledger->g = &g;
  ledger->stop = &stop;
  RareEventEstimate r;
  r.method = s.method;
  r.confidence = s.confidence;
  OT::Log::Show(OT::Log::NONE);  // its warnings (e.g. NAIS's dropped mixture weights) are not the user's to act on
  // OpenTURNS sorts and evaluates densities with its own TBB threads; the episodes have the
  // pool's, so it keeps to the calling thread (its results do not depend on it).
  OT::TBB::SetThreadsNumber(1);
  OT::RandomGenerator::SetSeed(s.seed);
  const OT::Normal input(static_cast<OT::UnsignedInteger>(n));
  const OT::Function f(BatchEvaluation(n, ledger));
  const OT::RandomVector X(input);
  const OT::CompositeRandomVector Y(f, X);
  const OT::ThresholdEvent event(Y, OT::Less(), 0.0);

  if (s.method == "mc") return PlainMonteCarlo(input, f, *ledger, s, std::move(r));
  const bool converged = s.method == "subset" ? RunSubset(event, *ledger, s, r) : RunNais(event, input, n, *ledger, s, r);
  if (converged) ConcludeEstimate(s, r);
  return r;
}

}  // namespace gaitproof
