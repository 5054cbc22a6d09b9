#include "store/store.h"

#include <sqlite3.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <cstring>

#include <sys/resource.h>
#include <unistd.h>

#include "core/error.h"
#include "store/record_codec.h"

namespace gaitproof {

namespace {

/// A table's columns, named once: the CREATE statement, the INSERT and the SELECT are built
/// from these lists, and the positional binds and reads below follow their order.
struct Column {
  const char* name;
  const char* decl;
};

constexpr Column kEpisodeColumns[] = {
    {"idx", "INTEGER PRIMARY KEY"},   {"seed", "INTEGER NOT NULL"},
    {"params_json", "TEXT NOT NULL"}, {"fell", "INTEGER NOT NULL"},
    {"t_fall_s", "REAL"},             {"fall_reason", "TEXT NOT NULL"},
    {"status", "TEXT NOT NULL"},      {"steps", "INTEGER NOT NULL"},
    {"sim_time_s", "REAL NOT NULL"},  {"terminated_early", "INTEGER NOT NULL"},
    {"figures_json", "TEXT NOT NULL"}, {"wall_time_s", "REAL NOT NULL"},
};
constexpr Column kVerdictColumns[] = {
    {"idx", "INTEGER NOT NULL"},
    {"requirement_id", "TEXT NOT NULL"},
    {"monitor", "TEXT NOT NULL"},
    {"unit", "TEXT NOT NULL"},
    {"passed", "INTEGER NOT NULL"},
    {"worst_margin", "REAL"},
    {"t_worst_s", "REAL NOT NULL"},
    {"first_violation_s", "REAL"},
    {"violation_duration_s", "REAL NOT NULL"},
    {"undefined_duration_s", "REAL NOT NULL"},
    {"char_scale", "REAL NOT NULL"},
    {"n_samples", "INTEGER NOT NULL"},
    {"reason", "TEXT NOT NULL"},
};
/// Where each episode came from and the scenario it ran (absent from databases written before
/// scenarios were kept; created on first write then).
constexpr Column kScenarioColumns[] = {
    {"idx", "INTEGER PRIMARY KEY"}, {"origin_json", "TEXT NOT NULL"}, {"scenario_json", "TEXT NOT NULL"}};

template <std::size_t N>
std::string Names(const Column (&cols)[N], const char* prefix = "") {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + std::string(prefix) + cols[i].name;
  return s;
}
template <std::size_t N>
std::string CreateTable(const char* table, const Column (&cols)[N], const char* extra = "",
                        bool if_not_exists = false) {
  std::string s = std::string("CREATE TABLE ") + (if_not_exists ? "IF NOT EXISTS " : "") + table + " (\n";
  for (std::size_t i = 0; i < N; ++i) s += std::string("  ") + cols[i].name + " " + cols[i].decl + (i + 1 < N || *extra ? ",\n" : "\n");
  if (*extra) s += std::string("  ") + extra + "\n";
  return s + ");\n";
}
template <std::size_t N>
std::string InsertInto(const char* table, const Column (&cols)[N]) {
  std::string q;
  for (std::size_t i = 0; i < N; ++i) q += i ? ", ?" : "?";
  return std::string("INSERT INTO ") + table + " (" + Names(cols) + ") VALUES (" + q + ")";
}

constexpr const char* kManifestSchema = R"SQL(
CREATE TABLE manifest (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  format TEXT NOT NULL,
  campaign_name TEXT NOT NULL,
  config_json TEXT NOT NULL,
  config_hash TEXT NOT NULL,
  code_version TEXT NOT NULL,
  provenance_json TEXT NOT NULL,
  episodes INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  created_utc TEXT NOT NULL,
  complete INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE run_info (
  key TEXT PRIMARY KEY,
  value_json TEXT NOT NULL
);
)SQL";

std::string ScenarioSchema() { return CreateTable("scenarios", kScenarioColumns, "", true); }

std::string Schema() {
  return kManifestSchema + CreateTable("episodes", kEpisodeColumns) +
         CreateTable("verdicts", kVerdictColumns, "PRIMARY KEY (idx, requirement_id)") + ScenarioSchema();
}

constexpr const char* kFormat = "gaitproof-results-1";

/// A JSON column of a stored row; a damaged value is an InputError naming the database, the
/// row and the column (never a bare JSON library message).
std::string ColumnWhere(const std::string& path, const std::string& row, const std::string& column) {
  return path + ": " + row + ": column " + column;
}
nlohmann::json ParseColumn(const std::string& path, const std::string& text, const std::string& column,
                           const std::string& row) {
  return JsonFromText(text, ColumnWhere(path, row, column));
}

/// SQLite's message, with the operating system's error when there is one (e.g. "File too large").
std::string SqliteError(sqlite3* db) {
  std::string msg = sqlite3_errmsg(db);
  const int sys = sqlite3_system_errno(db);
  if (sys != 0) msg += std::string(" (") + std::strerror(sys) + ")";
  const int code = sqlite3_extended_errcode(db);
  if ((code & 0xff) == SQLITE_IOERR || (code & 0xff) == SQLITE_FULL) {
    if (code == SQLITE_IOERR_WRITE || code == SQLITE_IOERR_FSYNC || code == SQLITE_IOERR_TRUNCATE)
      msg += " while writing";
    // A write refused by the file size limit (EFBIG: SIGXFSZ is ignored by the CLI) is named.
    struct rlimit lim {};
    if (getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY)
      msg += "; the process's file size limit (ulimit -f) is " + std::to_string(lim.rlim_cur) +
             " bytes (File too large)";
  }
  return msg;
}

/// RAII prepared statement.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::string& path) : db_(db) {
    if (const int rc = sqlite3_prepare_v2(db, sql, -1, &s_, nullptr); rc != SQLITE_OK) {
      const int primary = rc & 0xff;
      if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
        throw InputError(path + ": the results database is damaged (" + sqlite3_errmsg(db) +
                         "); restore it, or re-run the campaign into a new folder");
      // A table or column of the format missing: a damaged or foreign file, not a failure of
      // the machine (fuzz/corpus/results_db/renamed_column.db).
      const std::string msg = sqlite3_errmsg(db);
      if (primary == SQLITE_ERROR && msg.rfind("no such ", 0) == 0)
        throw InputError(path + ": not a gaitproof results database of this format, or damaged (" + msg + ")");
      throw RuntimeFailure(path + ": SQLite prepare failed: " + msg);
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() { return s_; }
  void Bind(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
  void Bind(int i, double v) {
    // SQLite cannot store NaN; infinities are stored as NULL (read back as +inf margins).
    if (std::isfinite(v)) sqlite3_bind_double(s_, i, v); else sqlite3_bind_null(s_, i);
  }
  void Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void BindNull(int i) { sqlite3_bind_null(s_, i); }
  bool Step(const std::string& path) {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    // A damaged file is bad input, like any other malformed input file (exit 2), not a
    // failure of the machine.
    const int primary = rc & 0xff;
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
      throw InputError(path + ": the results database is damaged (" + SqliteError(db_) +
                       "); restore it, or re-run the campaign into a new folder");
    throw RuntimeFailure(path + ": SQLite step failed: " + SqliteError(db_));
  }
  void Reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::int64_t Int(int c) { return sqlite3_column_int64(s_, c); }
  double Real(int c) { return sqlite3_column_double(s_, c); }
  bool IsNull(int c) { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  std::string Text(int c) {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_{nullptr};
};

void Exec(sqlite3* db, const char* sql, const std::string& path) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    sqlite3_free(err);
    const std::string msg = SqliteError(db);
    throw RuntimeFailure(path + ": SQLite: " + msg);
  }
}

}  // namespace

ResultStore::ResultStore(sqlite3* db, std::string path, bool writable)
    : db_(db), writable_(writable), path_(std::move(path)) {
  // A file that is not a database fails here; Open then refuses it by name.
  try {
    Stmt t(db_, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'scenarios'", path_);
    has_scenarios_ = t.Step(path_);
  } catch (const RuntimeFailure&) {
    has_scenarios_ = false;
  } catch (...) {
    // A damaged file (InputError): the destructor does not run for a constructor that throws,
    // so the connection is closed here (fuzz/corpus/results_db/damaged_schema.db).
    sqlite3_close(db_);
    throw;
  }
}

ResultStore::~ResultStore() {
  // Back to a single file once the writer is done (a no-op while another connection, such as a
  // `status` reader, still has it open): read-only openers of a WAL database leave -wal and
  // -shm files behind that they may not delete.
  if (writable_) sqlite3_exec(db_, "PRAGMA journal_mode=DELETE;", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
}

namespace {

sqlite3* OpenOrThrow(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw RuntimeFailure(path + ": cannot open database: " + msg);
  }
  sqlite3_busy_timeout(db, 10000);
  return db;
}

void WriteInfo(sqlite3* db, const std::string& path, const std::string& key, const nlohmann::json& value) {
  Stmt s(db, "INSERT OR REPLACE INTO run_info (key, value_json) VALUES (?, ?)", path);
  s.Bind(1, key);
  s.Bind(2, value.dump());
  s.Step(path);
}

/// A temporary name beside `path`, unique to this process: two creators never share one, and
/// what a killed creator left behind is never reused.
std::string PartName(const std::string& path) { return path + ".part-" + std::to_string(getpid()); }

/// Gives `from` the name `to` unless `to` exists (then InputError naming it; `from` is removed).
/// A hard link is made and `from` unlinked: unlike rename, nothing at `to` is ever replaced.
void PublishNoClobber(const std::string& from, const std::string& to) {
  if (link(from.c_str(), to.c_str()) != 0) {
    const int err = errno;
    std::error_code ec;
    if (err == EEXIST) {
      std::filesystem::remove(from, ec);
      throw InputError(to + ": results database already exists (created by another process meanwhile)");
    }
    if (err != EPERM && err != ENOTSUP && err != EXDEV) {
      std::filesystem::remove(from, ec);
      throw RuntimeFailure(to + ": cannot create: " + std::strerror(err));
    }
    // A filesystem without hard links: rename, after checking (the folder's lock, taken by the
    // caller, keeps other writers out).
    if (std::filesystem::exists(to)) {
      std::filesystem::remove(from, ec);
      throw InputError(to + ": results database already exists");
    }
    std::filesystem::rename(from, to);
    return;
  }
  unlink(from.c_str());
}

/// Removes a stale temporary file `part` of `path` left by a process of the same id. A path
/// that cannot hold a file is refused with its real cause (the temporary name is ours, not the
/// user's).
void RemoveStalePart(const std::string& path, const std::string& part) {
  std::error_code ec;
  std::filesystem::remove(part, ec);
  if (!ec) return;
  const int e = ec.value();
  const std::string why = path + ": cannot create the results database: " + ec.message();
  if (e == ENOTDIR || e == ELOOP || e == ENOENT || e == ENAMETOOLONG) throw InputError(why);
  throw RuntimeFailure(why);
}

/// Writes the schema, the manifest and `info` into a fresh database at `part`, then publishes it
/// as `path`: a crash leaves either nothing at `path` or a database with its manifest.
void CreateAtomically(const std::string& path, const std::string& part, const Manifest& m,
                      const nlohmann::json& info) {
  RemoveStalePart(path, part);
  sqlite3* db = OpenOrThrow(part, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  try {
    Exec(db, "BEGIN", part);
    Exec(db, Schema().c_str(), part);
    {
      Stmt s(db,
             "INSERT INTO manifest (id, format, campaign_name, config_json, config_hash, "
             "code_version, provenance_json, episodes, seed, created_utc) "
             "VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
             part);
      s.Bind(1, std::string(kFormat));
      s.Bind(2, m.campaign_name);
      s.Bind(3, m.config.dump());
      s.Bind(4, m.config_hash);
      s.Bind(5, m.code_version);
      s.Bind(6, m.provenance.dump());
      s.Bind(7, m.episodes);
      s.Bind(8, static_cast<std::int64_t>(m.seed));
      s.Bind(9, m.created_utc);
      s.Step(part);
    }
    for (auto it = info.begin(); it != info.end(); ++it) WriteInfo(db, part, it.key(), it.value());
    Exec(db, "COMMIT", part);
  } catch (...) {
    sqlite3_close(db);
    std::filesystem::remove(part);
    throw;
  }
  sqlite3_close(db);
  PublishNoClobber(part, path);
}

}  // namespace

std::unique_ptr<ResultStore> ResultStore::Create(const std::string& path, const Manifest& m,
                                                 const nlohmann::json& info) {
  if (std::filesystem::exists(path)) throw InputError(path + ": results database already exists");
  CreateAtomically(path, PartName(path), m, info);
  sqlite3* db = OpenOrThrow(path, SQLITE_OPEN_READWRITE);
  std::unique_ptr<ResultStore> store(new ResultStore(db, path, true));
  Exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", path);
  return store;
}

std::unique_ptr<ResultStore> ResultStore::Open(const std::string& path, bool read_only) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such results database");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, expected a results database (DIR/results.db)");
  // A database to write is first checked read-only: a file that is not one is refused without
  // being touched (opening it for writing would turn an empty file into a database).
  if (!read_only) Open(path, true);
  sqlite3* db = nullptr;
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw InputError(path + ": cannot open database: " + msg);
  }
  std::unique_ptr<ResultStore> store(new ResultStore(db, path, !read_only));
  sqlite3_busy_timeout(db, 10000);
  if (!read_only) Exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", path);
  try {
    Stmt s(db, "SELECT format FROM manifest WHERE id = 1", path);
    if (!s.Step(path) || s.Text(0) != kFormat)
      throw InputError(path + ": not a gaitproof results database (no manifest)");
  } catch (const RuntimeFailure&) {
    throw InputError(path + ": not a gaitproof results database");
  }
  return store;
}

void ResultStore::Write(const std::vector<EpisodeResult>& results) {
  if (results.empty()) return;
  Exec(db_, "BEGIN IMMEDIATE", path_);
  try {
    if (!has_scenarios_) {
      Exec(db_, ScenarioSchema().c_str(), path_);
      has_scenarios_ = true;
    }
    Stmt e(db_, InsertInto("episodes", kEpisodeColumns).c_str(), path_);
    Stmt v(db_, InsertInto("verdicts", kVerdictColumns).c_str(), path_);
    Stmt sc(db_, InsertInto("scenarios", kScenarioColumns).c_str(), path_);
    for (const auto& r : results) {
      e.Reset();
      e.Bind(1, r.index);
      e.Bind(2, static_cast<std::int64_t>(r.seed));
      e.Bind(3, ParamsText(r.params));
      e.Bind(4, std::int64_t{r.fell ? 1 : 0});
      if (r.t_fall_s) e.Bind(5, *r.t_fall_s); else e.BindNull(5);
      e.Bind(6, r.fall_reason);
      e.Bind(7, std::string(StatusName(r.status)));
      e.Bind(8, r.steps);
      e.Bind(9, r.sim_time_s);
      e.Bind(10, std::int64_t{r.terminated_early ? 1 : 0});
      e.Bind(11, FiguresText(r.figures));
      e.Bind(12, r.wall_time_s);
      e.Step(path_);
      for (const auto& vd : r.verdicts) {
        v.Reset();
        v.Bind(1, r.index);
        v.Bind(2, vd.requirement_id);
        v.Bind(3, vd.monitor);
        v.Bind(4, vd.unit);
        v.Bind(5, std::int64_t{vd.passed ? 1 : 0});
        v.Bind(6, vd.worst_margin);
        v.Bind(7, vd.t_worst_s);
        if (vd.first_violation_s) v.Bind(8, *vd.first_violation_s); else v.BindNull(8);
        v.Bind(9, vd.violation_duration_s);
        v.Bind(10, vd.undefined_duration_s);
        v.Bind(11, vd.char_scale);
        v.Bind(12, static_cast<std::int64_t>(vd.n_samples));
        v.Bind(13, vd.reason);
        v.Step(path_);
      }
      if (!r.scenario.is_null()) {
        sc.Reset();
        sc.Bind(1, r.index);
        sc.Bind(2, OriginText(r.origin));
        sc.Bind(3, r.scenario.dump());
        sc.Step(path_);
      }
    }
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  Exec(db_, "COMMIT", path_);
}

void ResultStore::MarkComplete() {
  Exec(db_, "UPDATE manifest SET complete = 1 WHERE id = 1", path_);
}

bool ResultStore::IsComplete() const {
  Stmt s(db_, "SELECT complete FROM manifest WHERE id = 1", path_);
  return s.Step(path_) && s.Int(0) != 0;
}

Manifest ResultStore::ReadManifest() const {
  Stmt s(db_,
         "SELECT campaign_name, config_json, config_hash, code_version, provenance_json, "
         "episodes, seed, created_utc FROM manifest WHERE id = 1",
         path_);
  if (!s.Step(path_)) throw InputError(path_ + ": database has no manifest");
  Manifest m;
  m.campaign_name = s.Text(0);
  m.config = ParseColumn(path_, s.Text(1), "manifest.config_json", "manifest");
  m.config_hash = s.Text(2);
  m.code_version = s.Text(3);
  m.provenance = ParseColumn(path_, s.Text(4), "manifest.provenance_json", "manifest");
  m.episodes = s.Int(5);
  m.seed = static_cast<std::uint64_t>(s.Int(6));
  m.created_utc = s.Text(7);
  return m;
}

std::vector<std::int64_t> ResultStore::Indices() const {
  Stmt s(db_, "SELECT idx FROM episodes ORDER BY idx", path_);
  std::vector<std::int64_t> out;
  while (s.Step(path_)) out.push_back(s.Int(0));
  return out;
}

std::int64_t ResultStore::Count() const {
  Stmt s(db_, "SELECT COUNT(*) FROM episodes", path_);
  s.Step(path_);
  return s.Int(0);
}

StoreTotals ResultStore::Totals() const {
  Stmt s(db_,
         "SELECT COUNT(*), COALESCE(SUM(fell), 0), COALESCE(SUM(status != 'ok'), 0), "
         "COALESCE(SUM(status = 'timeout'), 0), COALESCE(SUM(status = 'crash'), 0) FROM episodes",
         path_);
  s.Step(path_);
  return {s.Int(0), s.Int(1), s.Int(2), s.Int(3), s.Int(4)};
}

std::vector<FaultTally> ResultStore::FaultTallies() const {
  // One pass in SQL over the evidence arrays: no episode is parsed in C++.
  Stmt s(db_, FaultTallySql(), path_);
  std::vector<FaultTally> out;
  while (s.Step(path_)) out.push_back({s.Int(0), s.Int(1), s.Int(2), s.Real(3)});
  return out;
}

void ResultStore::SetInfo(const std::string& key, const nlohmann::json& value) {
  // Databases written before run_info existed get the table on first use.
  Exec(db_, "CREATE TABLE IF NOT EXISTS run_info (key TEXT PRIMARY KEY, value_json TEXT NOT NULL)", path_);
  WriteInfo(db_, path_, key, value);
}

std::optional<nlohmann::json> ResultStore::GetInfo(const std::string& key) const {
  {
    Stmt t(db_, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'run_info'", path_);
    if (!t.Step(path_)) return std::nullopt;
  }
  Stmt s(db_, "SELECT value_json FROM run_info WHERE key = ?", path_);
  s.Bind(1, key);
  if (!s.Step(path_)) return std::nullopt;
  return ParseColumn(path_, s.Text(0), "run_info.value_json", "run_info key '" + key + "'");
}

namespace {

/// "3, 5-9, 12 ..." for a sorted list, at most `limit` items.
std::string DescribeIndices(const std::vector<std::int64_t>& v, std::size_t limit = 20) {
  std::ostringstream os;
  std::size_t items = 0;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (items == limit) {
      os << ", ...";
      break;
    }
    os << (items ? ", " : "") << v[i];
    if (j > i) os << "-" << v[j];
    ++items;
    i = j + 1;
  }
  return os.str();
}

}  // namespace

void ResultStore::Merge(const std::string& out_path, const std::vector<std::string>& shard_paths,
                        const std::function<void(ResultStore&)>& finish) {
  if (shard_paths.empty()) throw InputError("merge: no shard databases given");
  if (std::filesystem::exists(out_path))
    throw InputError(out_path + ": results database already exists; merge writes a new one");
  struct Shard {
    std::string path;
    Manifest manifest;
    std::optional<nlohmann::json> shard;
    std::vector<std::int64_t> indices;
    bool has_scenarios;
  };
  std::vector<Shard> shards;
  for (const auto& p : shard_paths) {
    auto s = Open(p, true);
    const std::string kind = s->Kind();
    if (kind != "sampled")
      throw InputError("merge refused: " + p + " holds chosen episodes (kind '" + kind +
                       "'), not the sampled indices of a campaign; merge joins shards of one sampled campaign");
    shards.push_back({p, s->ReadManifest(), s->GetInfo("shard"), s->Indices(), s->has_scenarios_});
  }
  const Manifest& first = shards.front().manifest;
  for (const auto& s : shards) {
    if (s.manifest.config_hash != first.config_hash)
      throw InputError("merge refused: " + s.path + " has config hash " + s.manifest.config_hash +
                       " but " + shards.front().path + " has " + first.config_hash +
                       " (shards of different campaigns)");
    if (s.manifest.episodes != first.episodes)
      throw InputError("merge refused: " + s.path + " has " + std::to_string(s.manifest.episodes) +
                       " episodes, " + shards.front().path + " " + std::to_string(first.episodes));
  }
  // Completeness: every index 0..n-1 exactly once.
  const std::int64_t n = first.episodes;
  std::vector<int> seen(static_cast<std::size_t>(n), -1);
  std::map<std::int64_t, std::vector<std::string>> doubled;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    for (std::int64_t i : shards[k].indices) {
      if (i < 0 || i >= n)
        throw InputError("merge refused: " + shards[k].path + " holds index " + std::to_string(i) +
                         " outside [0, " + std::to_string(n) + ")");
      int& owner = seen[static_cast<std::size_t>(i)];
      if (owner >= 0) {
        auto& where = doubled[i];
        if (where.empty()) where.push_back(shards[static_cast<std::size_t>(owner)].path);
        where.push_back(shards[k].path);
      } else {
        owner = static_cast<int>(k);
      }
    }
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t i = 0; i < n; ++i)
    if (seen[static_cast<std::size_t>(i)] < 0) missing.push_back(i);
  if (!missing.empty() || !doubled.empty()) {
    std::string msg = "merge refused (nothing written):";
    if (!missing.empty())
      msg += " " + std::to_string(missing.size()) + " of " + std::to_string(n) +
             " episodes missing (indices " + DescribeIndices(missing) + ")";
    if (!doubled.empty()) {
      msg += std::string(missing.empty() ? "" : ";") + " " + std::to_string(doubled.size()) +
             " episodes present more than once (";
      std::size_t shown = 0;
      for (const auto& [i, where] : doubled) {
        if (shown++ == 5) {
          msg += ", ...";
          break;
        }
        msg += (shown > 1 ? "; " : "") + std::string("index ") + std::to_string(i) + " in";
        for (const auto& w : where) msg += " " + w;
      }
      msg += ")";
    }
    throw InputError(msg);
  }

  nlohmann::json merged_from = nlohmann::json::array();
  for (const auto& s : shards)
    merged_from.push_back({{"path", s.path},
                           {"code_version", s.manifest.code_version},
                           {"created_utc", s.manifest.created_utc},
                           {"shard", s.shard ? *s.shard : nlohmann::json(nullptr)},
                           {"episodes", s.indices.size()}});
  const std::string part = PartName(out_path);
  CreateAtomically(part + ".db", part, first, {{"merged_from", merged_from}});
  // The merged database is filled under a temporary name and appears only when complete.
  const std::string tmp = part + ".db";
  try {
    sqlite3* db = OpenOrThrow(tmp, SQLITE_OPEN_READWRITE);
    std::unique_ptr<ResultStore> out(new ResultStore(db, tmp, true));
    Exec(db, "PRAGMA synchronous=OFF", tmp);
    for (const auto& s : shards) {
      Stmt a(db, "ATTACH DATABASE ? AS shard", tmp);
      a.Bind(1, s.path);
      a.Step(tmp);
      Exec(db, "BEGIN", tmp);
      Exec(db, "INSERT INTO episodes SELECT * FROM shard.episodes", tmp);
      Exec(db, "INSERT INTO verdicts SELECT * FROM shard.verdicts ORDER BY idx, rowid", tmp);
      if (s.has_scenarios) Exec(db, "INSERT INTO scenarios SELECT * FROM shard.scenarios", tmp);
      Exec(db, "COMMIT", tmp);
      Exec(db, "DETACH DATABASE shard", tmp);
    }
    out->MarkComplete();
    if (finish) finish(*out);
  } catch (...) {
    std::filesystem::remove(tmp);
    throw;
  }
  PublishNoClobber(tmp, out_path);
}

namespace {
std::string SelectEpisodes() { return "SELECT " + Names(kEpisodeColumns) + " FROM episodes"; }
std::string SelectVerdicts() { return "SELECT " + Names(kVerdictColumns) + " FROM verdicts"; }

EpisodeResult ReadEpisodeRow(Stmt& s, const std::string& path) {
  EpisodeResult r;
  r.index = s.Int(0);
  r.seed = static_cast<std::uint64_t>(s.Int(1));
  const std::string row = "episode " + std::to_string(r.index);
  r.params = ParamsFromText(s.Text(2), ColumnWhere(path, row, "episodes.params_json"));
  r.fell = s.Int(3) != 0;
  if (!s.IsNull(4)) r.t_fall_s = s.Real(4);
  r.fall_reason = s.Text(5);
  r.status = StatusFromText(s.Text(6), ColumnWhere(path, row, "episodes.status"));
  r.steps = s.Int(7);
  r.sim_time_s = s.Real(8);
  r.terminated_early = s.Int(9) != 0;
  r.figures = FiguresFromText(s.Text(10), ColumnWhere(path, row, "episodes.figures_json"));
  r.wall_time_s = s.Real(11);
  return r;
}

Verdict ReadVerdictRow(Stmt& s) {
  Verdict v;
  v.requirement_id = s.Text(1);
  v.monitor = s.Text(2);
  v.unit = s.Text(3);
  v.passed = s.Int(4) != 0;
  v.worst_margin = s.IsNull(5) ? std::numeric_limits<double>::infinity() : s.Real(5);
  v.t_worst_s = s.Real(6);
  if (!s.IsNull(7)) v.first_violation_s = s.Real(7);
  v.violation_duration_s = s.Real(8);
  v.undefined_duration_s = s.Real(9);
  v.char_scale = s.Real(10);
  v.n_samples = static_cast<long>(s.Int(11));
  v.reason = s.Text(12);
  return v;
}
}  // namespace

EpisodeResult ResultStore::Read(std::int64_t index) const {
  Stmt s(db_, (SelectEpisodes() + " WHERE idx = ?").c_str(), path_);
  s.Bind(1, index);
  if (!s.Step(path_)) throw InputError(path_ + ": no episode with index " + std::to_string(index));
  EpisodeResult r = ReadEpisodeRow(s, path_);
  Stmt v(db_, (SelectVerdicts() + " WHERE idx = ? ORDER BY rowid").c_str(), path_);
  v.Bind(1, index);
  while (v.Step(path_)) r.verdicts.push_back(ReadVerdictRow(v));
  ReadScenario(&r);
  return r;
}

void ResultStore::ReadScenario(EpisodeResult* r) const {
  if (!has_scenarios_) return;
  Stmt s(db_, "SELECT origin_json, scenario_json FROM scenarios WHERE idx = ?", path_);
  s.Bind(1, r->index);
  if (!s.Step(path_)) return;
  r->origin = OriginFromText(s.Text(0), ColumnWhere(path_, "episode " + std::to_string(r->index), "scenarios.origin_json"));
  r->scenario = ParseStored(s.Text(1), "scenarios.scenario_json", r->index);
}

nlohmann::json ResultStore::ParseStored(const std::string& text, const char* column, std::int64_t index) const {
  return ParseColumn(path_, text, column, "episode " + std::to_string(index));
}

std::string ResultStore::Kind() const {
  const auto k = GetInfo("kind");
  return k && k->is_string() ? k->get<std::string>() : std::string("sampled");
}

std::int64_t ResultStore::NextIndex() const {
  Stmt s(db_, "SELECT COALESCE(MAX(idx) + 1, 0) FROM episodes", path_);
  s.Step(path_);
  return s.Int(0);
}

void ResultStore::ForEach(const std::function<void(const EpisodeResult&)>& fn, bool with_scenarios) const {
  // Two ordered cursors merged by index: one pass, memory flat in the number of episodes.
  Stmt e(db_, (SelectEpisodes() + " ORDER BY idx").c_str(), path_);
  Stmt v(db_, (SelectVerdicts() + " ORDER BY idx, rowid").c_str(), path_);
  bool have_v = v.Step(path_);
  while (e.Step(path_)) {
    EpisodeResult r = ReadEpisodeRow(e, path_);
    while (have_v && v.Int(0) < r.index) have_v = v.Step(path_);
    while (have_v && v.Int(0) == r.index) {
      r.verdicts.push_back(ReadVerdictRow(v));
      have_v = v.Step(path_);
    }
    if (with_scenarios) ReadScenario(&r);
    fn(r);
  }
}

}  // namespace gaitproof
