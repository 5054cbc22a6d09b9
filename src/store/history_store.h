#pragma once
/// The history database of the nightly runs (SQLite), one file across builds:
///
///   history_meta(key PRIMARY KEY, value)          "format" = "gaitproof-history-1"
///   entries(build, campaign, config_hash, code_version, run_created_utc, appended_utc, source,
///           summary_json, PRIMARY KEY (campaign, config_hash, run_created_utc))
///
/// A build is one `history append`: every results database appended together shares its build
/// number (1, 2, ...). An entry is the summary of one run (report/history.h writes and reads
/// `summary_json`); a run already recorded (same campaign, config hash and creation time) is
/// not recorded twice. Campaigns are told apart by name: entries of different names are
/// different series, never merged.
///
/// A file that is not a history database (another SQLite database, a damaged file, anything
/// else) is refused with InputError naming it, before anything is written: it is left exactly
/// as it was. A new history is created under a temporary name and published without replacing
/// anything. An append is one transaction: all its entries are recorded, or none.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

struct sqlite3;

namespace gaitproof {

struct HistoryEntry {
  std::int64_t build{0};
  std::string campaign;
  std::string config_hash;
  std::string code_version;
  std::string run_created_utc;
  std::string appended_utc;
  std::string source;  ///< the results database it was read from
  nlohmann::json summary = nlohmann::json::object();
};

class HistoryStore {
 public:
  /// Opens an existing history (checked read-only first), or creates it when `path` does not
  /// exist and `create` is set. InputError naming the file for anything that is not one.
  static std::unique_ptr<HistoryStore> Open(const std::string& path, bool create);
  /// Read-only.
  static std::unique_ptr<HistoryStore> OpenReadOnly(const std::string& path);
  ~HistoryStore();
  HistoryStore(const HistoryStore&) = delete;
  HistoryStore& operator=(const HistoryStore&) = delete;

  /// Records `entries` as one new build (their `build` fields are set) in one transaction and
  /// returns the build number; entries already recorded are left out and listed in `skipped`.
  /// Returns 0 (and records nothing) when every entry was already recorded.
  std::int64_t Append(std::vector<HistoryEntry>& entries, std::vector<std::string>* skipped);
  /// Every entry, by build then campaign.
  std::vector<HistoryEntry> ReadAll() const;

  const std::string& path() const { return path_; }

 private:
  HistoryStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_;
  std::string path_;
};

}  // namespace gaitproof
