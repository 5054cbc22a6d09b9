#pragma once
/// The embedded results store (SQLite). One database per campaign run:
///
///   manifest(id = 1, campaign_name, config_json, config_hash, code_version, provenance_json,
///            episodes, seed, created_utc, complete)
///   episodes(idx PRIMARY KEY, seed, params_json, fell, t_fall_s, fall_reason, status, steps,
///            sim_time_s, terminated_early, figures_json, wall_time_s)
///   verdicts(idx, requirement_id, monitor, unit, passed, worst_margin, t_worst_s,
///            first_violation_s, violation_duration_s, undefined_duration_s, char_scale,
///            n_samples, reason, PRIMARY KEY (idx, requirement_id))
///   scenarios(idx PRIMARY KEY, origin_json, scenario_json)   where each episode came from
///            ({"kind": "sampled", "index": i} or a search's record) and the scenario it ran
///            (engine/scenario.h); absent in databases written before scenarios were kept
///   run_info(key PRIMARY KEY, value_json)    facts about the run that are not the campaign:
///            "shard" {k, n} (a shard database), "fault_coverage" (engine/faults.h),
///            "merged_from" [{path, code_version, created_utc, shard}] (a merged database),
///            "kind" (absent: "sampled"; else what chose the episodes, e.g. "envelope")
///
/// Kinds: a sampled database holds indices 0..n-1 of its campaign; resume, shards, merge and
/// completeness apply to it. A database of chosen episodes (kind != sampled) holds rows
/// 0, 1, ... in the order they were run, each replayable from its scenario; merge refuses it.
///
/// A database is created atomically (written as `<path>.part`, then renamed): it either does
/// not exist or holds its manifest. An episode row is written once (idx is the primary key):
/// a resumed run writes only the indices that are absent, so none is counted twice.
///
/// `config_json` is the fully resolved campaign (robot spec and requirement set inlined,
/// defaults included); `config_hash` its SHA-256. Writes are batched in transactions; a reader
/// never sees a half-written episode. Not thread-safe: one writer thread owns a ResultStore.
#include <functional>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "store/record_codec.h"
#include "store/result.h"

struct sqlite3;

namespace gaitproof {

struct Manifest {
  std::string campaign_name;
  nlohmann::json config = nlohmann::json::object();  ///< resolved campaign
  std::string config_hash;
  std::string code_version;
  nlohmann::json provenance = nlohmann::json::object();
  std::int64_t episodes{0};
  std::uint64_t seed{0};
  std::string created_utc;
};

/// Counts over the stored episodes.
struct StoreTotals {
  std::int64_t episodes{0};
  std::int64_t falls{0};
  std::int64_t not_ok{0};     ///< status != "ok" (solver_failure, timeout, crash)
  std::int64_t timeouts{0};
  std::int64_t crashes{0};    ///< status "crash": the worker process of an isolated run died
};

/// Per fault of the campaign, over the stored episodes: in how many episodes it was present
/// (drawn to act), in how many it took effect (moved its signal), its largest effect. Read from
/// params_json's "faults" evidence array (engine/episode.h).
struct FaultTally {
  std::int64_t fault{0};
  std::int64_t present{0};
  std::int64_t effective{0};
  double max_abs_effect{0.0};
};

class ResultStore {
 public:
  /// Creates a new database at `path` (fails if it exists) and writes the manifest and the
  /// run_info entries of `info` (an object), all in one step.
  static std::unique_ptr<ResultStore> Create(const std::string& path, const Manifest& manifest,
                                             const nlohmann::json& info = nlohmann::json::object());
  /// Opens an existing database. Throws InputError if missing or not a gaitproof database.
  static std::unique_ptr<ResultStore> Open(const std::string& path, bool read_only);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// Writes a batch of results in one transaction.
  void Write(const std::vector<EpisodeResult>& results);

  /// Marks the run complete (every episode written). An incomplete database is a run that was
  /// interrupted.
  void MarkComplete();
  bool IsComplete() const;

  Manifest ReadManifest() const;
  /// Indices present, ascending.
  std::vector<std::int64_t> Indices() const;
  /// Reads one episode (throws InputError if absent).
  EpisodeResult Read(std::int64_t index) const;
  /// Calls `fn` for every episode in index order (with its origin and scenario when
  /// `with_scenarios`; Read always reads them).
  void ForEach(const std::function<void(const EpisodeResult&)>& fn, bool with_scenarios = false) const;
  /// "sampled" (a campaign's indices 0..n-1: resume, shards, merge and completeness apply) or
  /// the name of what chose its episodes (run_info "kind", e.g. "explicit", "envelope").
  std::string Kind() const;
  /// One past the largest index stored (0 when empty): the next row of a database of chosen
  /// episodes.
  std::int64_t NextIndex() const;
  std::int64_t Count() const;
  StoreTotals Totals() const;
  std::vector<FaultTally> FaultTallies() const;

  /// run_info entries (see the schema above).
  void SetInfo(const std::string& key, const nlohmann::json& value);
  std::optional<nlohmann::json> GetInfo(const std::string& key) const;

  /// Merges shard databases into a new database at `out_path`. Refuses (InputError, writing
  /// nothing) unless every shard holds the same config hash and episode count n and every
  /// index 0..n-1 is present in exactly one shard; the message names the shards, the missing
  /// and the doubled indices. `finish` runs on the merged store before it appears at
  /// `out_path` (the engine records its fault coverage there). The result is marked complete.
  static void Merge(const std::string& out_path, const std::vector<std::string>& shard_paths,
                    const std::function<void(ResultStore&)>& finish = {});

  const std::string& path() const { return path_; }

 private:
  ResultStore(sqlite3* db, std::string path, bool writable);
  void ReadScenario(EpisodeResult* r) const;
  nlohmann::json ParseStored(const std::string& text, const char* column, std::int64_t index) const;
  sqlite3* db_;
  bool has_scenarios_{false};
  bool writable_;
  std::string path_;
};

}  // namespace gaitproof
