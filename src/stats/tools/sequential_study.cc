// Error rates under optional stopping (docs/monitors.md §5.4): Bernoulli streams at failure
// rates below, at and above an allowed probability p0, looked at after every batch until a
// decision or a maximum episode count, decided (a) by the anytime-valid confidence sequence of
// stats/sequential.h and (b) naively, by a fixed-n Clopper-Pearson bound recomputed at every look.
//
//   sequential_study [SEQUENCES] [BATCH] [SEED]     (defaults 100000, 100, 1)
//
// Prints one row per (p0, p, method): the share of streams that ended "meets", "fails" and
// undecided, the wrong decisions' share with a 95 % Clopper-Pearson interval, and the episodes
// to a decision (mean and 95th percentile over the decided streams).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "stats/stats.h"
#include "stats/sequential.h"

using namespace gaitproof;
using namespace gaitproof::stats;

namespace {

/// Per look j (after (j + 1)·batch episodes): the largest failure count that decides "meets"
/// (−1: none) and the smallest that decides "fails" (n + 1: none).
struct Thresholds {
  std::vector<std::int64_t> meet, fail;
};

template <class Upper, class Lower>
Thresholds MakeThresholds(std::int64_t looks, std::int64_t batch, double p0, Upper upper, Lower lower) {
  Thresholds t;
  for (std::int64_t j = 0; j < looks; ++j) {
    const std::int64_t n = (j + 1) * batch;
    std::int64_t k = 0;
    while (k <= n && upper(k, n) <= p0) ++k;
    t.meet.push_back(k - 1);
    k = 0;
    while (k <= n && !(lower(k, n) > p0)) ++k;
    t.fail.push_back(k);
  }
  return t;
}

struct Tally {
  std::int64_t meets{0}, fails{0}, open{0};
  std::vector<std::int64_t> decided_at;
  void Print(const char* method, double p0, double p, std::int64_t streams) const {
    const bool above = p > p0;
    const std::int64_t wrong = above ? meets : fails;
    const ProbabilityInterval ci = ClopperPearsonInterval(wrong, streams, 0.95);
    std::vector<std::int64_t> d = decided_at;
    std::sort(d.begin(), d.end());
    double mean = 0.0;
    for (std::int64_t x : d) mean += static_cast<double>(x);
    mean = d.empty() ? 0.0 : mean / static_cast<double>(d.size());
    const std::int64_t p95 = d.empty() ? 0 : d[static_cast<std::size_t>(0.95 * static_cast<double>(d.size() - 1))];
    const double total = static_cast<double>(streams);
    std::printf("| %g | %g | %s | %.5f | %.5f | %.5f | %s %.5f [%.5f, %.5f] | %.0f | %lld |\n", p0, p, method,
                static_cast<double>(meets) / total, static_cast<double>(fails) / total,
                static_cast<double>(open) / total, above ? "false meets" : "false fails",
                static_cast<double>(wrong) / total, ci.lo, ci.hi, mean, static_cast<long long>(p95));
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t streams = argc > 1 ? std::atoll(argv[1]) : 100000;
  const std::int64_t batch = argc > 2 ? std::atoll(argv[2]) : 100;
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  if (streams <= 0 || batch <= 0) {
    std::fprintf(stderr, "usage: sequential_study [SEQUENCES > 0] [BATCH > 0] [SEED]\n");
    return 2;
  }
  const double alpha = 0.05;
  std::printf("streams %lld per case, a look after every %lld episodes, at most 30/p0 episodes, alpha %g, seed %llu\n\n",
              static_cast<long long>(streams), static_cast<long long>(batch), alpha, static_cast<unsigned long long>(seed));
  std::printf("| p0 | p | method | meets | fails | undecided | wrong decisions [95 %% CI] | mean episodes to decide | p95 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (double p0 : {1e-2, 1e-3}) {
    const std::int64_t looks = static_cast<std::int64_t>(30.0 / p0) / batch;
    const BetaBinomialSequence cs = BetaBinomialSequence::ForBound(p0, alpha);
    const Thresholds seq = MakeThresholds(
        looks, batch, p0, [&](std::int64_t k, std::int64_t n) { return cs.At(k, n).hi; },
        [&](std::int64_t k, std::int64_t n) { return cs.At(k, n).lo; });
    const Thresholds naive = MakeThresholds(
        looks, batch, p0, [&](std::int64_t k, std::int64_t n) { return ClopperPearsonUpper(k, n, 1.0 - alpha); },
        [&](std::int64_t k, std::int64_t n) { return ClopperPearsonInterval(k, n, 1.0 - 2.0 * alpha).lo; });
    for (double p : {p0 / 2.0, p0, 1.25 * p0, 2.0 * p0}) {
      std::mt19937_64 rng(seed);
      std::binomial_distribution<std::int64_t> draw(batch, p);
      Tally ts, tn;
      for (std::int64_t s = 0; s < streams; ++s) {
        std::int64_t k = 0;
        bool seq_done = false, naive_done = false;
        for (std::int64_t j = 0; j < looks && !(seq_done && naive_done); ++j) {
          k += draw(rng);
          const std::int64_t n = (j + 1) * batch;
          auto decide = [&](const Thresholds& t, Tally& tally, bool& done) {
            if (done) return;
            if (k <= t.meet[static_cast<std::size_t>(j)]) ++tally.meets;
            else if (k >= t.fail[static_cast<std::size_t>(j)]) ++tally.fails;
            else return;
            tally.decided_at.push_back(n);
            done = true;
          };
          decide(seq, ts, seq_done);
          decide(naive, tn, naive_done);
        }
        if (!seq_done) ++ts.open;
        if (!naive_done) ++tn.open;
      }
      ts.Print("confidence sequence", p0, p, streams);
      tn.Print("repeated Clopper-Pearson", p0, p, streams);
    }
  }
  return 0;
}
