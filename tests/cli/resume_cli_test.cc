// The real binary killed (SIGKILL) or interrupted (SIGINT) mid-run, then resumed: the export
// equals that of an uninterrupted run. Shards merged on the command line, refusals, warnings.
#include <catch2/catch.hpp>

#include "cli/cli_util.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

using gaitproof::cli_testing::Outcome;
Outcome Sh(const std::string& args) { return gaitproof::cli_testing::Run(args); }

std::string Stdout(const std::string& args) {
  const std::string cmd = std::string(GAITPROOF_EXE) + " " + args + " 2>/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 65536> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  pclose(p);
  return out;
}

fs::path Scratch(const std::string& name) { return gaitproof::cli_testing::Scratch("gaitproof_cli_resume", name); }

std::string Root() { return GAITPROOF_SOURCE_DIR; }
std::string Smoke() { return Root() + "/campaigns/smoke_lipm.yaml"; }

/// Starts `gaitproof args...` as a child with stdout+stderr into `log`.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    std::vector<char*> argv;
    std::string exe = GAITPROOF_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

/// Episodes stored so far (0 while the database does not exist).
long Stored(const std::string& db) {
  if (!fs::exists(db)) return 0;
  const Outcome o = Sh("status " + db);
  const auto at = o.output.find("episodes: ");
  if (o.exit_code != 0 || at == std::string::npos) return 0;
  return std::stol(o.output.substr(at + 10));
}

/// Waits until the running child has committed some episodes; false if it finished first.
bool WaitForRows(pid_t pid, const std::string& db, long at_least) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    if (Stored(db) >= at_least) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

constexpr const char* kEpisodes = "160";

}  // namespace

TEST_CASE("A run killed with SIGKILL resumes to the export of an uninterrupted run") {
  const auto dir = Scratch("sigkill");
  const std::string ref = (dir / "ref").string(), out = (dir / "killed").string();
  REQUIRE(Sh("run " + Smoke() + " --out " + ref + " --episodes " + kEpisodes + " --threads 2 --quiet").exit_code == 0);
  const std::string db = out + "/results.db";
  const pid_t pid = Spawn({"run", Smoke(), "--out", out, "--episodes", kEpisodes, "--threads", "1", "--quiet"},
                          (dir / "log.txt").string());
  REQUIRE(WaitForRows(pid, db, 1));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const long before = Stored(db);
  INFO("stored at the kill: " << before);
  REQUIRE(before > 0);
  REQUIRE(before < std::stol(kEpisodes));  // killed midway, not after the end
  CHECK(Sh("status " + db).output.find("incomplete") != std::string::npos);
  // Running again without --resume is refused; with it, the run completes.
  CHECK(Sh("run " + Smoke() + " --out " + out + " --episodes " + kEpisodes + " --quiet").exit_code == 2);
  const Outcome resumed = Sh("run " + Smoke() + " --out " + out + " --episodes " + kEpisodes + " --threads 2 --resume --quiet");
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  const std::string a = Stdout("export " + ref + "/results.db"), b = Stdout("export " + db);
  CHECK(!a.empty());
  CHECK(a == b);
  CHECK(Sh("status " + db).output.find("complete") != std::string::npos);
}

TEST_CASE("Ctrl-C finishes the episodes in flight, prints the resume command and exits 130") {
  const auto dir = Scratch("sigint");
  const std::string out = (dir / "run").string(), db = out + "/results.db";
  const std::string log = (dir / "log.txt").string();
  const pid_t pid = Spawn({"run", Smoke(), "--out", out, "--episodes", kEpisodes, "--threads", "1", "--quiet"}, log);
  REQUIRE(WaitForRows(pid, db, 1));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string text = ReadFile(log);
  INFO(text);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(text.find("interrupted:") != std::string::npos);
  CHECK(text.find("--resume") != std::string::npos);
  const long stored = Stored(db);
  CHECK(stored < std::stol(kEpisodes));
  const Outcome resumed = Sh("run " + Smoke() + " --out " + out + " --episodes " + kEpisodes + " --threads 2 --resume --quiet");
  REQUIRE(resumed.exit_code == 0);
  const std::string ref = (dir / "ref").string();
  REQUIRE(Sh("run " + Smoke() + " --out " + ref + " --episodes " + kEpisodes + " --threads 2 --quiet").exit_code == 0);
  CHECK(Stdout("export " + db) == Stdout("export " + ref + "/results.db"));
}

TEST_CASE("Resuming a changed campaign is refused, naming both hashes") {
  const auto dir = Scratch("changed");
  const std::string out = (dir / "r").string();
  REQUIRE(Sh("run " + Smoke() + " --out " + out + " --episodes 4 --quiet").exit_code == 0);
  const Outcome o = Sh("run " + Smoke() + " --out " + out + " --episodes 5 --resume --quiet");
  INFO(o.output);
  CHECK(o.exit_code == 2);
  CHECK(o.output.find("cannot resume") != std::string::npos);
  // The stored hash (from status) and the new one (after "hashes to ") are both named.
  const std::string st = Sh("status " + out + "/results.db").output;
  const auto at = st.find("config hash ");
  REQUIRE(at != std::string::npos);
  const std::string stored = st.substr(at + 12, 64);
  CHECK(o.output.find("config hash " + stored) != std::string::npos);
  const auto now = o.output.find("hashes to ");
  REQUIRE(now != std::string::npos);
  const std::string given = o.output.substr(now + 10, 64);
  CHECK(given.size() == 64);
  CHECK(given != stored);
}

TEST_CASE("Shards on the command line merge to the whole run, merge refuses gaps and doubles") {
  const auto dir = Scratch("merge");
  const std::string d = dir.string();
  REQUIRE(Sh("run " + Smoke() + " --out " + d + "/whole --threads 1 --quiet").exit_code == 0);
  REQUIRE(Sh("run " + Smoke() + " --out " + d + "/s --shard 0/2 --quiet").exit_code == 0);
  REQUIRE(Sh("run " + Smoke() + " --out " + d + "/s --shard 1/2 --quiet").exit_code == 0);
  CHECK(fs::exists(d + "/s/shard-0-of-2.db"));
  CHECK(Sh("run " + Smoke() + " --out " + d + "/s --shard 2/2 --quiet").exit_code == 2);
  const Outcome gap = Sh("merge " + d + "/m.db " + d + "/s/shard-0-of-2.db");
  CHECK(gap.exit_code == 2);
  CHECK(gap.output.find("missing") != std::string::npos);
  const Outcome dup = Sh("merge " + d + "/m.db " + d + "/s/shard-0-of-2.db " + d + "/s/shard-1-of-2.db " + d + "/s/shard-1-of-2.db");
  CHECK(dup.exit_code == 2);
  CHECK(dup.output.find("more than once") != std::string::npos);
  CHECK_FALSE(fs::exists(d + "/m.db"));
  const Outcome ok = Sh("merge " + d + "/m.db " + d + "/s/shard-0-of-2.db " + d + "/s/shard-1-of-2.db");
  INFO(ok.output);
  REQUIRE(ok.exit_code == 0);
  CHECK(Stdout("export " + d + "/m.db") == Stdout("export " + d + "/whole/results.db"));
  // A foreign campaign's shard.
  REQUIRE(Sh("run " + Smoke() + " --out " + d + "/f --shard 1/2 --seed 99 --quiet").exit_code == 0);
  const Outcome foreign = Sh("merge " + d + "/m2.db " + d + "/s/shard-0-of-2.db " + d + "/f/shard-1-of-2.db");
  CHECK(foreign.exit_code == 2);
  CHECK(foreign.output.find("config hash") != std::string::npos);
  CHECK_FALSE(fs::exists(d + "/m2.db"));
}

TEST_CASE("A fault that never takes effect prints a WARNING naming it, the exit code stays 0") {
  const auto dir = Scratch("warning");
  const std::string file = (dir / "c.yaml").string();
  std::ofstream(file) << "robot: " << Root() << "/spec/robots/gtx3.yaml\nrequirements: " << Root()
                      << "/spec/requirements/walking.yaml\nname: never\nplant: lipm\ngait:\n"
                         "  - {until_s: 2.0, vx_mps: 0.0625}\nduration_s: 2.0\nepisodes: 3\n"
                         "faults:\n  - {channel: feedback.com, type: bias, offset: 0.01, trigger: {support: double}}\n";
  const Outcome o = Sh("run " + file + " --out " + (dir / "o").string() + " --quiet");
  INFO(o.output);
  CHECK(o.exit_code == 0);
  CHECK(o.output.find("WARNING: fault faults[0]: feedback.com bias never took effect in any of 3 episodes") != std::string::npos);
  CHECK(Sh("status " + (dir / "o" / "results.db").string()).output.find("ineffective fault: faults[0]") != std::string::npos);
  // An undeclared channel is refused before anything is written.
  std::ofstream(file) << "robot: " << Root() << "/spec/robots/gtx3.yaml\nrequirements: " << Root()
                      << "/spec/requirements/walking.yaml\nname: never\nplant: lipm\ngait:\n"
                         "  - {until_s: 2.0, vx_mps: 0.0625}\nduration_s: 2.0\nepisodes: 3\n"
                         "faults:\n  - {channel: servo.l_knee, type: bias, offset: 0.01, trigger: {at_s: 1}}\n";
  const Outcome bad = Sh("run " + file + " --out " + (dir / "bad").string() + " --quiet");
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("faults[0].channel") != std::string::npos);
  CHECK(bad.output.find(file) != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "bad"));
  // The run help documents the interrupted exit code.
  CHECK(Sh("run --help").output.find("130 interrupted") != std::string::npos);
}
