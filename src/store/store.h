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
///
/// `config_json` is the fully resolved campaign (robot spec and requirement set inlined,
/// defaults included); `config_hash` its SHA-256. Writes are batched in transactions; a reader
/// never sees a half-written episode. Not thread-safe: one writer thread owns a ResultStore.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

class ResultStore {
 public:
  /// Creates a new database at `path` (fails if it exists) and writes the manifest.
  static std::unique_ptr<ResultStore> Create(const std::string& path, const Manifest& manifest);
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
  /// Calls `fn` for every episode in index order.
  void ForEach(const std::function<void(const EpisodeResult&)>& fn) const;
  std::int64_t Count() const;

  const std::string& path() const { return path_; }

 private:
  ResultStore(sqlite3* db, std::string path);
  sqlite3* db_;
  std::string path_;
};

}  // namespace gaitproof
