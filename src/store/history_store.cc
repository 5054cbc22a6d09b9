#include "store/history_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace gaitproof {

namespace {

constexpr const char* kHistoryFormat = "gaitproof-history-1";

constexpr const char* kSchema =
    "CREATE TABLE history_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "CREATE TABLE entries (build INTEGER NOT NULL, campaign TEXT NOT NULL, config_hash TEXT NOT NULL,"
    " code_version TEXT NOT NULL, run_created_utc TEXT NOT NULL, appended_utc TEXT NOT NULL,"
    " source TEXT NOT NULL, summary_json TEXT NOT NULL,"
    " PRIMARY KEY (campaign, config_hash, run_created_utc));"
    "CREATE INDEX entries_build ON entries (build);";

void Exec(sqlite3* db, const std::string& sql, const std::string& path) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw RuntimeFailure(path + ": " + msg);
  }
}

/// A prepared statement that finalizes itself.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw RuntimeFailure(path + ": " + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  void Bind(int i, const std::string& v) { sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT); }
  void Bind(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw RuntimeFailure(path_ + ": " + sqlite3_errmsg(sqlite3_db_handle(s_)));
  }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::int64_t Int(int c) const { return sqlite3_column_int64(s_, c); }

 private:
  sqlite3_stmt* s_{nullptr};
  std::string path_;
};

std::string NotAHistory(const std::string& path, const std::string& why) {
  return path + ": not a gaitproof history database (" + why +
         "); it was left as it was. Give `history append` a new file name to start a history";
}

/// Opens `path` read-only and checks it is a history database; InputError otherwise.
sqlite3* OpenChecked(const std::string& path, bool read_only) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, expected a history database");
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the history database");
    char head[16] = {};
    in.read(head, sizeof head);
    if (in.gcount() != 16 || std::memcmp(head, "SQLite format 3", 16) != 0)
      throw InputError(NotAHistory(path, "no SQLite header"));
  }
  for (int pass = 0; pass < (read_only ? 1 : 2); ++pass) {
    const bool ro = pass == 0;
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(path.c_str(), &db, ro ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
      const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw InputError(NotAHistory(path, "cannot open: " + msg));
    }
    sqlite3_busy_timeout(db, 10000);
    if (ro) {
      try {
        Statement check(db, "PRAGMA quick_check", path);
        if (!check.Step() || check.Text(0) != "ok") throw InputError(NotAHistory(path, "damaged: " + check.Text(0)));
        Statement s(db, "SELECT value FROM history_meta WHERE key = 'format'", path);
        if (!s.Step() || s.Text(0) != kHistoryFormat)
          throw InputError(NotAHistory(path, "no history_meta format " + std::string(kHistoryFormat)));
        Statement cols(db, "SELECT build, campaign, config_hash, code_version, run_created_utc, appended_utc, source, summary_json FROM entries LIMIT 0", path);
        cols.Step();
      } catch (const InputError&) {
        sqlite3_close(db);
        throw;
      } catch (const RuntimeFailure& e) {
        sqlite3_close(db);
        throw InputError(NotAHistory(path, e.what()));
      }
    }
    if (pass + 1 == (read_only ? 1 : 2)) return db;
    sqlite3_close(db);
  }
  return nullptr;  // not reached
}

}  // namespace

namespace {

/// Removes a stale temporary file `part` of `path` left by a process of the same id. A path
/// that cannot hold a file is refused with its real cause (the temporary name is ours, not the
/// user's).
void RemoveStalePart(const std::string& path, const std::string& part) {
  std::error_code ec;
  std::filesystem::remove(part, ec);
  if (!ec) return;
  const int e = ec.value();
  const std::string why = path + ": cannot create the history database: " + ec.message();
  if (e == ENOTDIR || e == ELOOP || e == ENOENT || e == ENAMETOOLONG) throw InputError(why);
  throw RuntimeFailure(why);
}

}  // namespace

std::unique_ptr<HistoryStore> HistoryStore::OpenReadOnly(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such history database");
  return std::unique_ptr<HistoryStore>(new HistoryStore(OpenChecked(path, true), path));
}

std::unique_ptr<HistoryStore> HistoryStore::Open(const std::string& path, bool create) {
  if (std::filesystem::exists(path) || !create)
    return std::unique_ptr<HistoryStore>(new HistoryStore(OpenChecked(path, false), path));
  // A new history: written under a name of this process, then linked to `path` (never replacing
  // a file that appeared meanwhile).
  const std::string part = path + ".part-" + std::to_string(getpid());
  RemoveStalePart(path, part);
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(part.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw RuntimeFailure(path + ": cannot create the history database: " + msg);
  }
  try {
    Exec(db, "BEGIN", part);
    Exec(db, kSchema, part);
    Exec(db, std::string("INSERT INTO history_meta (key, value) VALUES ('format', '") + kHistoryFormat + "')", part);
    Exec(db, "COMMIT", part);
  } catch (...) {
    sqlite3_close(db);
    std::filesystem::remove(part);
    throw;
  }
  sqlite3_close(db);
  if (link(part.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::filesystem::remove(part);
    if (err != EEXIST) throw RuntimeFailure(path + ": cannot create the history database: " + std::strerror(err));
  } else {
    unlink(part.c_str());
  }
  return std::unique_ptr<HistoryStore>(new HistoryStore(OpenChecked(path, false), path));
}

HistoryStore::~HistoryStore() { sqlite3_close(db_); }

std::int64_t HistoryStore::Append(std::vector<HistoryEntry>& entries, std::vector<std::string>* skipped) {
  Exec(db_, "BEGIN IMMEDIATE", path_);
  try {
    std::int64_t build = 1;
    {
      Statement s(db_, "SELECT COALESCE(MAX(build), 0) + 1 FROM entries", path_);
      if (s.Step()) build = s.Int(0);
    }
    std::int64_t written = 0;
    for (auto& e : entries) {
      Statement exists(db_, "SELECT build FROM entries WHERE campaign = ? AND config_hash = ? AND run_created_utc = ?", path_);
      exists.Bind(1, e.campaign);
      exists.Bind(2, e.config_hash);
      exists.Bind(3, e.run_created_utc);
      if (exists.Step()) {
        if (skipped)
          skipped->push_back(e.source + ": already recorded in build " + std::to_string(exists.Int(0)) +
                             " (campaign " + e.campaign + ", created " + e.run_created_utc + ")");
        e.build = exists.Int(0);
        continue;
      }
      e.build = build;
      Statement ins(db_,
                    "INSERT INTO entries (build, campaign, config_hash, code_version, run_created_utc, "
                    "appended_utc, source, summary_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                    path_);
      ins.Bind(1, build);
      ins.Bind(2, e.campaign);
      ins.Bind(3, e.config_hash);
      ins.Bind(4, e.code_version);
      ins.Bind(5, e.run_created_utc);
      ins.Bind(6, e.appended_utc);
      ins.Bind(7, e.source);
      ins.Bind(8, e.summary.dump());
      ins.Step();
      ++written;
    }
    Exec(db_, "COMMIT", path_);
    return written ? build : 0;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<HistoryEntry> HistoryStore::ReadAll() const {
  std::vector<HistoryEntry> out;
  Statement s(db_,
              "SELECT build, campaign, config_hash, code_version, run_created_utc, appended_utc, source, "
              "summary_json FROM entries ORDER BY build, campaign, run_created_utc",
              path_);
  while (s.Step()) {
    HistoryEntry e;
    e.build = s.Int(0);
    e.campaign = s.Text(1);
    e.config_hash = s.Text(2);
    e.code_version = s.Text(3);
    e.run_created_utc = s.Text(4);
    e.appended_utc = s.Text(5);
    e.source = s.Text(6);
    e.summary = nlohmann::json::parse(s.Text(7), nullptr, false);
    if (e.summary.is_discarded() || !e.summary.is_object())
      throw InputError(path_ + ": build " + std::to_string(e.build) + ", campaign " + e.campaign +
                       ": summary_json is not a JSON object (a damaged history database)");
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace gaitproof
