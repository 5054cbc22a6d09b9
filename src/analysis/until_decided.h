#pragma once
/// `gaitproof certify CAMPAIGN.yaml --until-decided --out DIR` (docs/monitors.md §5.4): runs the
/// campaign's sampled episodes 0, 1, 2, ... in looks of `look_episodes` until every requirement
/// with an allowed failure probability is decided by the anytime-valid confidence sequence of
/// stats/sequential.h (meets or fails), or `max_episodes` are run.
///
/// The database is an ordinary run of the campaign with `max_episodes` planned: its rows are
/// the sampled indices 0..n−1 (a look decides on the whole prefix 0..n−1, never on whichever
/// episodes finished first, so that the decisions do not depend on the thread count and long,
/// surviving episodes are not under-represented), so it replays, merges and resumes like any
/// run. A stopped run resumes with `--resume` and goes on with the looks it had taken. Under
/// `mpirun -np R` rank 0 takes the looks and writes every output, and each look's episodes are
/// spread over the R ranks (run.executor); the database and the certificate are one process's.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/run_options.h"
#include "engine/campaign.h"
#include "stats/sequential.h"

namespace gaitproof {

struct UntilDecidedOptions {
  std::int64_t look_episodes{100};      ///< episodes between two looks
  std::int64_t max_episodes{100000};    ///< stop undecided here
  AnalysisRun run;                      ///< threads, progress, out_dir, resume, stop, executor
  /// Episodes per batch handed to run.executor (when set; e.g. 64 per MPI rank).
  std::int64_t executor_batch{64};
};

/// One requirement's sequential decision.
struct RequirementDecision {
  std::string id;
  double allowed{0.0};                  ///< max_failure_probability
  std::int64_t k{0}, n{0};              ///< failures in the episodes looked at
  stats::Decision decision{stats::Decision::kInconclusive};
  std::int64_t decided_at{-1};          ///< episodes at the deciding look (−1: undecided)
  stats::RateInterval interval;         ///< the running intersection at the last look
  double prior_a{1.0}, prior_b{1.0};
};

struct UntilDecidedResult {
  std::vector<RequirementDecision> requirements;
  std::vector<std::int64_t> looks;      ///< episodes at each look
  std::int64_t episodes{0};             ///< the prefix looked at last
  double alpha{0.05};
  bool interrupted{false};
  stats::Decision decision{stats::Decision::kInconclusive};  ///< all meet / any fails / neither
};

/// Runs the looks. InputError for a sweep, a requirement without an allowed probability, or
/// option values out of range.
UntilDecidedResult RunUntilDecided(const Campaign& c, const UntilDecidedOptions& options);

/// DIR/certificate.json ("gaitproof-certificate-1"): the stopping rule, the looks, each
/// requirement's decision and the episode count at which it came.
nlohmann::json CertificateJson(const Campaign& c, const UntilDecidedOptions& options, const UntilDecidedResult& r);
/// The same for people.
std::string CertificateTable(const Campaign& c, const UntilDecidedResult& r);
/// 0 every requirement meets, 1 one fails, 4 undecided.
int UntilDecidedExitCode(const UntilDecidedResult& r);

}  // namespace gaitproof
