// Bad input tried on the real binary: every refusal exits 2, names the file and the key, and
// leaves nothing behind; readers refuse databases that are incomplete or still being written.
#include <catch2/catch.hpp>

#include "cli/cli_util.h"

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "store/folder_lock.h"

namespace fs = std::filesystem;

namespace {

using gaitproof::cli_testing::Outcome;
using gaitproof::cli_testing::Run;

fs::path Scratch(const std::string& name) { return gaitproof::cli_testing::Scratch("gaitproof_cli_hardening", name); }
std::string Root() { return GAITPROOF_SOURCE_DIR; }
std::string Smoke() { return Root() + "/campaigns/smoke_lipm.yaml"; }

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

/// The smoke campaign with absolute paths, written into `dir`, its first `from` replaced by `to`.
std::string SmokeWith(const fs::path& dir, const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadText(Smoke());
  if (!from.empty()) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  text = std::regex_replace(text, std::regex("\\.\\./spec/"), Root() + "/spec/");
  return WriteFile(dir / name, text);
}

/// Runs a shell command line (for ulimit), returns its exit code and combined output.
Outcome Shell(const std::string& line) {
  std::FILE* p = popen((line + " 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

void Sql(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err);
  INFO((err ? err : ""));
  sqlite3_free(err);
  sqlite3_close(h);
  REQUIRE(rc == SQLITE_OK);
}

/// A run's database with its last `drop` of `n` episodes removed and the completeness flag
/// cleared: what a run killed before its end leaves.
std::string IncompleteRun(const fs::path& dir, int n, int drop) {
  const std::string out = (dir / "run").string();
  const Outcome r = Run("run " + Smoke() + " --out " + out + " --episodes " + std::to_string(n) + " --threads 2 --quiet");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string db = out + "/results.db";
  const std::string cut = std::to_string(n - drop);
  Sql(db, "DELETE FROM episodes WHERE idx >= " + cut + "; DELETE FROM verdicts WHERE idx >= " + cut +
              "; DELETE FROM scenarios WHERE idx >= " + cut + "; UPDATE manifest SET complete = 0;");
  return db;
}

}  // namespace

TEST_CASE("A tick count duration_s / period_s beyond the limit is refused at load, naming both keys") {
  const auto dir = Scratch("ticks");
  const std::string out = (dir / "out").string();
  for (const auto& [from, to] : {std::make_pair(std::string("duration_s: 8.0"), std::string("duration_s: 1e17")),
                                 std::make_pair(std::string("period_s: 0.008"), std::string("period_s: 1e-320")),
                                 std::make_pair(std::string("period_s: 0.008"), std::string("period_s: 1e-9"))}) {
    const std::string file = SmokeWith(dir, "c.yaml", from, to);
    for (const std::string& cmd : {"validate " + file, "run " + file + " --out " + out + " --quiet"}) {
      const Outcome o = Run(cmd);
      INFO(cmd << "\n" << o.output);
      CHECK(o.exit_code == 2);
      CHECK(o.output.find(file) != std::string::npos);
      CHECK(o.output.find("duration_s") != std::string::npos);
      CHECK(o.output.find("controller.period_s") != std::string::npos);
      CHECK(o.output.find("ticks") != std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
}

TEST_CASE("Validate refuses what run would: a degenerate robot, invalid UTF-8, implausible pushes") {
  const auto dir = Scratch("agree");
  const std::string out = (dir / "out").string();
  // A robot spec whose COM height makes the gait degenerate.
  std::string robot = ReadText(Root() + "/spec/robots/gtx3.yaml");
  robot = std::regex_replace(robot, std::regex("com_height_m: 0\\.256"), "com_height_m: 1e-6");
  robot = std::regex_replace(robot, std::regex("urdf: plants/"), "urdf: " + Root() + "/plants/");
  const std::string robot_file = WriteFile(dir / "tiny_robot.yaml", robot);
  struct Case {
    std::string from, to, file_named, key;
  };
  const Case cases[] = {
      {"robot: ../spec/robots/gtx3.yaml", "robot: " + robot_file, robot_file, "com_height_m"},
      {"description: short paper-protocol campaign on the LIPM (used by the tests)", "description: \"caf\xe9\"", "",
       "description"},
      {"x: {uniform: [-10, 10]}", "x: {uniform: [-1e9, 10]}", "", "faults[0].force_N.x"},
      {"x: {uniform: [-10, 10]}", "x: {normal: {mean: 0, std: 1e6}}", "", "faults[0].force_N.x"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string file = SmokeWith(dir, "c" + std::to_string(n++) + ".yaml", c.from, c.to);
    for (const std::string& cmd : {"validate " + file, "run " + file + " --out " + out + " --quiet"}) {
      const Outcome o = Run(cmd);
      INFO(cmd << "\n" << o.output);
      CHECK(o.exit_code == 2);
      CHECK(o.output.find(c.file_named.empty() ? file : c.file_named) != std::string::npos);
      CHECK(o.output.find("'" + c.key) != std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
  // Integral values written in exponent form are integers; fractions are not.
  CHECK(Run("validate " + SmokeWith(dir, "e1.yaml", "episodes: 24", "episodes: 1e12")).output.find("1000000000000 episodes") !=
        std::string::npos);
  CHECK(Run("validate " + SmokeWith(dir, "e2.yaml", "episodes: 24", "episodes: 2.4e1")).exit_code == 0);
  const Outcome frac = Run("validate " + SmokeWith(dir, "e3.yaml", "episodes: 24", "episodes: 2.5"));
  CHECK(frac.exit_code == 2);
  CHECK(frac.output.find("key 'episodes'") != std::string::npos);
}

TEST_CASE("A campaign of 1e12 episodes starts at once and stops on SIGINT") {
  const auto dir = Scratch("huge");
  const std::string file = SmokeWith(dir, "c.yaml", "episodes: 24", "episodes: 1000000000000");
  const std::string out = (dir / "out").string();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::FILE* f = std::fopen((dir / "log").c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    execl(GAITPROOF_EXE, GAITPROOF_EXE, "run", file.c_str(), "--out", out.c_str(), "--threads", "2", "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Started: the database appears and fills.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out + "/results.db") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CHECK(fs::exists(out + "/results.db"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  INFO(ReadText(dir / "log"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(ReadText(dir / "log").find("--resume") != std::string::npos);
}

namespace {

/// Starts `gaitproof run FILE --out OUT --threads 1 --quiet [EXTRA]` with its output in `log`,
/// waits until its database exists, sends SIGTERM, and returns the wait status.
int RunThenTerminate(const fs::path& dir, const std::string& file, const char* extra) {
  const std::string out = (dir / "out").string();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::FILE* f = std::fopen((dir / "log").c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    execl(GAITPROOF_EXE, GAITPROOF_EXE, "run", file.c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
          extra, static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out + "/results.db") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace

// One unpushed episode of 80,000 s at 8 ms (the 1e7-tick limit) takes the CVODE LIPM far
// longer than the 10 s bound, so only the bound can end the run.
TEST_CASE("SIGTERM ends a run within its bound while an episode is far from done, in-process and isolated") {
  const auto dir = Scratch("bounded_stop");
  const std::string file = SmokeWith(dir, "c.yaml", "duration_s: 8.0", "duration_s: 80000.0");
  {
    std::string text = ReadText(file);
    text.erase(text.find("faults:"));  // no pushes: the walk never ends early
    WriteFile(file, text);
  }
  SECTION("in-process: the watchdog exits 130 after 10 s and says so") {
    const int status = RunThenTerminate(dir, file, nullptr);
    INFO(ReadText(dir / "log"));
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(ReadText(dir / "log").find("did not finish within 10 s") != std::string::npos);
  }
  SECTION("isolated: the episode's process is killed after the 2 s grace and nothing is stored for it") {
    const int status = RunThenTerminate(dir, file, "--isolate");
    INFO(ReadText(dir / "log"));
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(ReadText(dir / "log").find("did not finish within 10 s") == std::string::npos);
    CHECK(ReadText(dir / "log").find("--threads 1 --isolate") != std::string::npos);  // the resume command
    const Outcome st = Run("status " + (dir / "out" / "results.db").string());
    CHECK(st.exit_code == 0);
    CHECK(st.output.find("episodes: 0 of 24 stored") != std::string::npos);
  }
}

TEST_CASE("compare and report --baseline refuse an incomplete run unless --allow-incomplete") {
  const auto dir = Scratch("incomplete");
  const std::string db = IncompleteRun(dir, 8, 3);
  const std::string baseline = Root() + "/reports/baselines/smoke_lipm.json";
  const Outcome cmp = Run("compare " + baseline + " " + db + " --out " + (dir / "cmp").string());
  INFO(cmp.output);
  CHECK(cmp.exit_code == 2);
  CHECK(cmp.output.find("5 of 8 episodes stored") != std::string::npos);
  CHECK(cmp.output.find("--resume") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "cmp"));
  // As a baseline, too.
  const Outcome cmp2 = Run("compare " + db + " " + db + " --out " + (dir / "cmp").string());
  CHECK(cmp2.exit_code == 2);
  const Outcome rb = Run("report " + db + " --out " + (dir / "rep").string() + " --baseline " + (dir / "b.json").string());
  INFO(rb.output);
  CHECK(rb.exit_code == 2);
  CHECK(rb.output.find("5 of 8 episodes stored") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "rep"));
  CHECK_FALSE(fs::exists(dir / "b.json"));
  // Allowed, loudly.
  const Outcome ok = Run("compare " + db + " " + db + " --out " + (dir / "cmp").string() + " --allow-incomplete");
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  CHECK(ok.output.find("WARNING") != std::string::npos);
  CHECK(ok.output.find("INCOMPLETE") != std::string::npos);
  // A plain report of a stopped run still works (it marks the run incomplete itself).
  CHECK(Run("report " + db + " --out " + (dir / "rep2").string()).exit_code == 0);
}

TEST_CASE("report refuses a database that a run is still writing, and readers never take the lock") {
  const auto dir = Scratch("writing");
  const std::string out = (dir / "run").string();
  REQUIRE(Run("run " + Smoke() + " --out " + out + " --episodes 3 --quiet").exit_code == 0);
  const std::string db = out + "/results.db";
  // This process plays the writer: it holds the folder's lock as a run does.
  gaitproof::FolderLock lock = gaitproof::FolderLock::Acquire(db);
  const std::string pid = std::to_string(getpid());
  const Outcome rep = Run("report " + db + " --out " + (dir / "rep").string());
  INFO(rep.output);
  CHECK(rep.exit_code == 2);
  CHECK(rep.output.find("still writing") != std::string::npos);
  CHECK(rep.output.find("pid " + pid) != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "rep"));
  // A second writer is refused at once, naming the holder and the folder; nothing is written.
  const Outcome second = Run("run " + Smoke() + " --out " + out + " --resume --quiet");
  CHECK(second.exit_code == 2);
  CHECK(second.output.find("pid " + pid) != std::string::npos);
  CHECK(second.output.find(out) != std::string::npos);
  // Readers go on.
  CHECK(Run("export " + db).exit_code == 0);
  CHECK(Run("status " + db).exit_code == 0);
  CHECK(Run("replay " + db + " --episode 1").exit_code == 0);
  const Outcome allowed = Run("report " + db + " --out " + (dir / "rep").string() + " --allow-incomplete");
  CHECK(allowed.exit_code == 0);
  CHECK(allowed.output.find("WARNING") != std::string::npos);
  // The readers did not disturb the lock: a writer is still refused.
  CHECK(Run("run " + Smoke() + " --out " + out + " --resume --quiet").exit_code == 2);
  lock.ReleaseAndRemove();
  CHECK(Run("report " + db + " --out " + (dir / "rep3").string()).exit_code == 0);
}

TEST_CASE("A baseline's index runs are checked against its episode count before they are expanded") {
  const auto dir = Scratch("baseline");
  std::string text = ReadText(Root() + "/reports/baselines/smoke_lipm.json");
  const std::regex runs("\"indices\": \\[\\s*\\[\\s*0,\\s*23\\s*\\]\\s*\\]");
  REQUIRE(std::regex_search(text, runs));
  const std::string bad = WriteFile(dir / "b.json", std::regex_replace(text, runs, "\"indices\": [[0, 9000000000000000]]"));
  const std::string out = (dir / "run").string();
  REQUIRE(Run("run " + Smoke() + " --out " + out + " --quiet").exit_code == 0);
  const Outcome o = Run("compare " + bad + " " + out + "/results.db --out " + (dir / "cmp").string());
  INFO(o.output);
  CHECK(o.exit_code == 2);
  CHECK(o.output.find(bad) != std::string::npos);
  CHECK(o.output.find("episodes.indices") != std::string::npos);
}

TEST_CASE("Smaller refusals: files, folders, empty values, damaged databases, full disks") {
  const auto dir = Scratch("small");
  const std::string out = (dir / "run").string();
  REQUIRE(Run("run " + Smoke() + " --out " + out + " --episodes 3 --quiet").exit_code == 0);
  const std::string db = out + "/results.db";

  // --out naming a file, an empty --out, an empty --episode.
  const std::string file = WriteFile(dir / "plain_file", "x");
  const Outcome o1 = Run("run " + Smoke() + " --out " + file + " --quiet");
  CHECK(o1.exit_code == 2);
  CHECK(o1.output.find(file) != std::string::npos);
  CHECK(ReadText(file) == "x");
  CHECK(Run("run " + Smoke() + " --out '' --quiet").exit_code == 2);
  CHECK(Run("replay " + db + " --episode ''").exit_code == 2);

  // --resume on a file that is not a database: refused, the file untouched.
  const fs::path notdb_dir = dir / "notdb";
  fs::create_directories(notdb_dir);
  WriteFile(notdb_dir / "results.db", "");
  const Outcome o2 = Run("run " + Smoke() + " --out " + notdb_dir.string() + " --resume --quiet");
  INFO(o2.output);
  CHECK(o2.exit_code == 2);
  CHECK(o2.output.find("results.db") != std::string::npos);
  CHECK(fs::file_size(notdb_dir / "results.db") == 0);
  CHECK_FALSE(fs::exists(notdb_dir / ".gaitproof.lock"));

  // A directory given as a campaign or a baseline.
  const Outcome o3 = Run("validate " + dir.string());
  CHECK(o3.exit_code == 2);
  CHECK(o3.output.find("is a directory") != std::string::npos);
  const Outcome o4 = Run("compare " + dir.string() + " " + db);
  CHECK(o4.exit_code == 2);
  CHECK(o4.output.find("is a directory") != std::string::npos);

  // replay --trace that cannot be written leaves no partial file.
  const fs::path trace_dir = dir / "trace_is_a_folder";
  fs::create_directories(trace_dir / "sub");
  const Outcome o5 = Run("replay " + db + " --episode 0 --trace " + trace_dir.string());
  CHECK(o5.exit_code == 3);
  CHECK_FALSE(fs::exists(trace_dir.string() + ".partial"));

  // A damaged row names the database, the episode and the column.
  const fs::path rot = dir / "rot";
  fs::create_directories(rot);
  fs::copy_file(db, rot / "results.db");
  Sql((rot / "results.db").string(), "UPDATE episodes SET params_json = 'xx{' WHERE idx = 1");
  const Outcome o6 = Run("export " + (rot / "results.db").string());
  INFO(o6.output);
  CHECK(o6.exit_code == 2);
  CHECK(o6.output.find((rot / "results.db").string()) != std::string::npos);
  CHECK(o6.output.find("episode 1") != std::string::npos);
  CHECK(o6.output.find("params_json") != std::string::npos);
  Sql((rot / "results.db").string(), "UPDATE manifest SET provenance_json = 'xx{'");
  const Outcome o7 = Run("status " + (rot / "results.db").string());
  CHECK(o7.exit_code == 2);
  CHECK(o7.output.find("provenance_json") != std::string::npos);

  // A file size limit: the write fails with EFBIG, the run exits 3 naming the error.
  const std::string limited = (dir / "limited").string();
  const Outcome o8 = Shell("ulimit -f 200; exec " + std::string(GAITPROOF_EXE) + " run " + Smoke() + " --out " + limited +
                           " --threads 1 --quiet");
  INFO(o8.output);
  CHECK(o8.exit_code == 3);
  CHECK(o8.output.find("File too large") != std::string::npos);
  CHECK(Run("status " + limited + "/results.db").exit_code == 0);  // what was committed is readable
}
