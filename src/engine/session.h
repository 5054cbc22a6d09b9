#pragma once
/// Chosen scenarios of one campaign run through the one episode loop (docs/scenarios.md §5): the
/// engine's interface for the analyses (src/analysis) and for the public API (src/api), which
/// wraps it in API-owned types. A session owns an episode pool and, optionally, a results
/// database of chosen episodes that it writes every episode to, or continues (resume).
///
/// A campaign with sweep axes is refused (InputError): a session runs one campaign. Run a sweep
/// with `RunCampaign` (engine/runner.h), or open a session on one of its points (`CampaignAt`,
/// engine/sweep.h).
///
/// Threading: a session owns a pool of worker threads (one plant each); call it from one
/// thread at a time. Results are a pure function of the scenarios: the same for any thread
/// count.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/campaign.h"
#include "engine/episode.h"
#include "engine/scenario.h"
#include "store/result.h"

namespace gaitproof {

class EpisodePool;
class ResultStore;

/// Runs one batch of requests, results in request order (e.g. an episode pool's RunBatch).
using BatchRunner = std::function<std::vector<EpisodeResult>(const std::vector<EpisodeRequest>&)>;
/// Runs one batch of requests in place of a session's own pool, e.g. spread over the processes
/// of an MPI job; `local` runs requests on this process's pool. Results in request order.
using BatchExecutor = std::function<std::vector<EpisodeResult>(
    const Campaign& campaign, const std::vector<EpisodeRequest>& requests, const BatchRunner& local)>;

/// What a session does with the episodes it runs.
struct ScenarioSessionOptions {
  int threads{0};            ///< worker threads; 0: all cores
  /// When non-empty, every episode run is written to this results database (created; it must
  /// not exist), a database of chosen episodes of kind `kind`. Rows are numbered 0, 1, ... in
  /// the order the scenarios were given.
  std::string db_path;
  std::string kind{"explicit"};
  /// run_info entries written with a new database (beside "kind"): what chose its episodes
  /// (e.g. a search's options). When resuming, each must equal the stored one.
  nlohmann::json info = nlohmann::json::object();
  /// With db_path naming an existing database: continue it instead of refusing. Its rows are
  /// the first episodes this session runs, in order: Run serves each of them from its row
  /// (checking that the row's origin and scenario are the ones asked for) and runs only the
  /// episodes past the stored ones. So a deterministic search killed at any moment and started
  /// again with the same inputs walks the same path, writes no row twice and ends with the
  /// database an uninterrupted search writes. A database of another campaign (config hash), of
  /// another kind, or whose `info` differs, or a row that is not the episode asked for, is
  /// refused (InputError naming it).
  bool resume{false};
  /// Where batches run; absent: the session's pool runs every request.
  BatchExecutor executor;
};

class ScenarioSession {
 public:
  /// Loads and validates a campaign file (InputError naming the file and the key).
  static ScenarioSession Load(const std::string& campaign_file, const ScenarioSessionOptions& options = {});
  /// A session on a campaign already loaded (e.g. modified by the caller, then re-validated by
  /// the caller's own means).
  explicit ScenarioSession(Campaign campaign, const ScenarioSessionOptions& options = {});
  ~ScenarioSession();
  ScenarioSession(ScenarioSession&&) noexcept;
  ScenarioSession& operator=(ScenarioSession&&) noexcept;

  const Campaign& campaign() const { return *campaign_; }

  /// The search box: per fault, the support of each of its distributions.
  std::vector<FaultBox> Box() const { return SearchBox(*campaign_); }

  /// A scenario with every fault of probability > 0 present, channel faults at the midpoint of
  /// their box (for a choice, its first value), and no push occurrence: a template to fill.
  /// Its noise key is (campaign seed, 0).
  Scenario EmptyScenario() const;

  /// Refuses (InputError naming the field) a scenario the campaign cannot run.
  void Validate(const Scenario& scenario) const;

  /// Validates every scenario first (none runs if one is invalid), then runs them on the pool;
  /// results in the order given, each carrying `origins[i]` (default {"kind": kind}).
  std::vector<EpisodeResult> Run(const std::vector<Scenario>& scenarios,
                                 const std::vector<nlohmann::json>& origins = {});
  /// Runs sampled episodes of the campaign by index (as `gaitproof run` would), not stored.
  std::vector<EpisodeResult> RunSampled(const std::vector<std::int64_t>& indices);

  /// The database episodes are written to, or null.
  const ResultStore* store() const { return store_.get(); }
  ResultStore* mutable_store() { return store_.get(); }
  /// Episodes served from a resumed database's rows so far (none were run again).
  std::int64_t resumed_episodes() const { return served_; }
  /// Rows the database held when the session opened it (0 for a new one).
  std::int64_t stored_at_start() const { return stored_; }

 private:
  std::unique_ptr<Campaign> campaign_;
  ScenarioSessionOptions options_;
  std::int64_t next_row_{0};
  std::int64_t stored_{0};
  std::int64_t served_{0};
  std::unique_ptr<EpisodePool> pool_;
  std::unique_ptr<ResultStore> store_;
};

/// The verdict for requirement `id` in `r`, or null.
const Verdict* FindVerdict(const EpisodeResult& r, const std::string& id);

/// True when `served` (a row's realised scenario) is what running `asked` serves: the same
/// noise key, presence and channel values, and push occurrences a prefix of those asked for (an
/// episode that ends early, at a fall, never reaches its later triggers).
bool ScenarioServedFrom(const nlohmann::json& asked, const nlohmann::json& served);

/// The results database of chosen episodes: creates `path` (which must not exist) with the
/// campaign's manifest and run_info kind. Used by ScenarioSession and by the analyses.
std::unique_ptr<ResultStore> CreateChosenStore(const Campaign& c, const std::string& path, const std::string& kind,
                                               const nlohmann::json& info = nlohmann::json::object());
/// Opens the database of chosen episodes at `path` to continue it: it must hold campaign `c`
/// (config hash), episodes of `kind`, every entry of `info` as given, and rows 0..n-1 all
/// present; InputError "<path>: cannot resume: ..." naming what differs. *stored = n.
std::unique_ptr<ResultStore> OpenChosenStoreToResume(const Campaign& c, const std::string& path, const std::string& kind,
                                                     const nlohmann::json& info, std::int64_t* stored);

}  // namespace gaitproof
