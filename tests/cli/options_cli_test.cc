// The option layer every command shares (src/cli/options.h), tried on the real binary: once per
// kind of value, and once per command. Every refusal exits 2, names the option (and the path),
// and leaves nothing behind.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_util.h"

namespace fs = std::filesystem;
using gaitproof::cli_testing::Outcome;
using gaitproof::cli_testing::Run;

namespace {

const std::string kRoot = GAITPROOF_SOURCE_DIR;
const std::string kSmoke = kRoot + "/campaigns/smoke_lipm.yaml";

fs::path Scratch(const std::string& name) { return gaitproof::cli_testing::Scratch("gaitproof_cli_options", name); }

std::string Write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// One refused invocation: its arguments and what its message must name.
struct Bad {
  std::string args, named;
};

void ExpectRefused(const Bad& k, const fs::path& out) {
  const Outcome r = Run(k.args);
  INFO(k.args << "\n" << r.output);
  CHECK(r.exit_code == 2);
  CHECK(Has(r.output, k.named));
  CHECK(r.output.size() < 2000);
  CHECK_FALSE(fs::exists(out));
}

}  // namespace

TEST_CASE("Each kind of value is refused the same way: empty, not a number, overflow, wrap, nan, out of bounds") {
  const auto dir = Scratch("kinds");
  const std::string out = (dir / "out").string();
  const std::string falsify = "falsify " + kSmoke + " --requirement FALL-01 --budget 1 --quiet --out " + out;
  const std::vector<Bad> cases = {
      // integers
      {falsify + " --seed ''", "--seed"},
      {falsify + " --seed -1", "--seed"},
      {falsify + " --seed 18446744073709551616", "--seed"},
      {falsify + " --seed 1.5", "--seed"},
      {falsify + " --seed 0x10", "--seed"},
      {falsify + " --seed ' 3'", "--seed"},
      {falsify + " --budget 99999999999999999999", "--budget"},
      {falsify + " --threads ''", "--threads"},
      {falsify + " --threads -5", "--threads"},
      {falsify + " --threads 100000", "--threads"},
      {falsify + " --threads 0", "--threads"},
      // reals
      {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --p0 nan", "--p0"},
      {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --p0 inf", "--p0"},
      {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --p0 ''", "--p0"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --resolution 1e400", "--resolution"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --duration 1e9", "--duration"},
      // text
      {falsify + " --optimizer ''", "--optimizer"},
      {"falsify " + kSmoke + " --requirement '' --quiet --out " + out, "--requirement"},
      // paths
      {"run " + kSmoke + " --quiet --out ''", "--out"},
      {"diff " + kSmoke + " " + kSmoke + " --out ''", "--out"},
  };
  for (const Bad& k : cases) ExpectRefused(k, out);
  // A value quoted back is cut: a 100,000-character seed is not repeated whole.
  const Outcome r = Run(falsify + " --seed " + std::string(100000, '7'));
  CHECK(r.exit_code == 2);
  CHECK(r.output.size() < 1000);
}

TEST_CASE("The same bad path gets exit 2 naming it in every command: /proc, a symbolic link loop, a name under a file") {
  const auto dir = Scratch("paths");
  const std::string db_dir = (dir / "db").string();
  REQUIRE(Run("run " + kSmoke + " --out " + db_dir + " --episodes 3 --quiet").exit_code == 0);
  const std::string db = db_dir + "/results.db";
  fs::create_symlink("loop", dir / "loop");
  Write(dir / "file", "x");
  const std::vector<std::string> bad_outputs = {"/proc/self", (dir / "loop").string(), (dir / "file" / "sub").string()};
  for (const std::string& p : bad_outputs) {
    const std::vector<Bad> cases = {
        {"run " + kSmoke + " --quiet --episodes 2 --out " + p, p},
        {"envelope " + kSmoke + " --quiet --directions 1 --phases 1 --out " + p, p},
        {"falsify " + kSmoke + " --requirement FALL-01 --budget 1 --quiet --out " + p, p},
        {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + p, p},
        {"sensitivity " + kSmoke + " --quiet --out " + p, p},
        {"report " + db + " --out " + p, p},
        {"report " + db + " --baseline " + p + "/b.json", p},
        {"compare " + db + " " + db + " --out " + p, p},
        {"diff " + db + " " + db + " --out " + p, p},
        {"certify " + kSmoke + " --until-decided --max-episodes 2 --quiet --out " + p, p},
        {"replay " + db + " --episode 0 --trace " + p + "/t.csv", p},
        {"merge " + p + "/m.db " + db, p},
        {"history append " + p + "/h.db " + db, p},
        {"history report " + db + " --out " + p, p},
        {"envelope-compare " + db + " " + db + " --out " + p, p},
    };
    for (const Bad& k : cases) {
      const Outcome r = Run(k.args);
      INFO(k.args << "\n" << r.output);
      CHECK(r.exit_code == 2);
      CHECK(Has(r.output, k.named));
    }
  }
  // Inputs that cannot be files: a loop, a name under a file.
  for (const std::string& p : {(dir / "loop").string(), (dir / "file" / "sub").string()}) {
    for (const std::string& args :
         {"status " + p, "export " + p, "validate " + p, "replay " + p + " --episode 0", "report " + p,
          "certify " + p, "compare " + p + " " + db, "diff " + db + " " + p, "merge " + (dir / "m.db").string() + " " + p,
          "history append " + (dir / "h.db").string() + " " + p, "history report " + p + " --out " + (dir / "o").string(),
          "stl check " + p + " --formula 'zmp_margin > 0'", "envelope-compare " + p + " " + p + " --out " +
          (dir / "o").string(), "run " + p, "envelope " + p + " --out " + (dir / "o").string()}) {
      const Outcome r = Run(args);
      INFO(args << "\n" << r.output);
      CHECK(r.exit_code == 2);
      CHECK(Has(r.output, p));
    }
  }
  CHECK_FALSE(fs::exists(dir / "m.db"));
  CHECK_FALSE(fs::exists(dir / "h.db"));
  CHECK_FALSE(fs::exists(dir / "o"));
}

TEST_CASE("Every command bounds its numbers before it writes anything") {
  const auto dir = Scratch("commands");
  const std::string out = (dir / "out").string();
  const std::string sens = kRoot + "/campaigns/sensitivity_lipm.yaml";
  const std::vector<Bad> cases = {
      {"run " + kSmoke + " --quiet --out " + out + " --episodes 0", "--episodes"},
      {"run " + kSmoke + " --quiet --out " + out + " --seed -1", "--seed"},
      {"run " + kSmoke + " --quiet --out " + out + " --threads 2000", "--threads"},
      {"replay " + kSmoke + " --episode -1", "--episode"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --threads -5", "--threads"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --threads 100000", "--threads"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --directions 1000000000", "--directions"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --phases 2000000000", "--phases"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --directions 1 --phases 1 --resolution 1e-17", "--resolution"},
      {"envelope " + kSmoke + " --quiet --out " + out + " --duration 9", "--duration"},
      {"falsify " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --threads 100000", "--threads"},
      {"falsify " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --budget 0", "--budget"},
      {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --threads -5", "--threads"},
      {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --seed -1", "--seed"},
      {"estimate " + kSmoke + " --requirement FALL-01 --quiet --out " + out + " --per-level 1e3", "--per-level"},
      {"sensitivity " + sens + " --quiet --out " + out + " --threads 100000", "--threads"},
      {"sensitivity " + sens + " --quiet --out " + out + " --bootstrap 2000000000", "--bootstrap"},
      {"sensitivity " + sens + " --quiet --out " + out + " --confidence nan", "--confidence"},
      {"sensitivity " + sens + " --quiet --out " + out + " --seed ''", "--seed"},
      {"certify " + kSmoke + " --until-decided --quiet --out " + out + " --threads 0", "--threads"},
      {"certify " + kSmoke + " --until-decided --quiet --out " + out + " --look 0", "--look"},
      {"certify " + kSmoke + " --until-decided --quiet --out " + out + " --seed 18446744073709551616", "--seed"},
      {"diff " + kSmoke + " " + kSmoke + " --out " + out + " --cp-threshold nan", "--cp-threshold"},
      {"diff " + kSmoke + " " + kSmoke + " --out " + out + " --triage-limit -1", "--triage-limit"},
      {"compare " + kSmoke + " " + kSmoke + " --out " + out + " --alpha inf", "--alpha"},
      {"history report " + kSmoke + " --out " + out + " --builds 0", "--builds"},
      {"history report " + kSmoke + " --out " + out + " --alpha ''", "--alpha"},
      {"stl check " + kSmoke + " --formula ''", "--formula"},
      {"stl check " + kSmoke + " --requirements " + kRoot + "/spec/requirements/walking.yaml --id ''", "--id"},
  };
  for (const Bad& k : cases) ExpectRefused(k, out);
}

TEST_CASE("status says what a search's database holds, not the campaign's episode count") {
  const auto dir = Scratch("status");
  const std::string out = (dir / "env").string();
  const Outcome e = Run("envelope " + kSmoke + " --quiet --directions 2 --phases 1 --resolution 0.1 --max-impulse 3 --out " +
                        out);
  INFO(e.output);
  REQUIRE(e.exit_code == 0);
  const Outcome s = Run("status " + out + "/results.db");
  INFO(s.output);
  CHECK(s.exit_code == 0);
  CHECK(Has(s.output, "stored by envelope"));
  CHECK(Has(s.output, ", complete"));
  CHECK_FALSE(Has(s.output, " of 24 stored"));
}

TEST_CASE("envelope-compare refuses a hand-corrupted envelope.json naming the file and the cell") {
  const auto dir = Scratch("compare");
  const std::string out = (dir / "env").string();
  REQUIRE(Run("envelope " + kSmoke + " --quiet --directions 2 --phases 1 --resolution 0.1 --max-impulse 3 --out " + out)
              .exit_code == 0);
  const std::string good = ReadText(out + "/envelope.json");
  const auto at = good.find("\"impulse_max_Ns\"");
  REQUIRE(at != std::string::npos);
  const auto colon = good.find(':', at);
  const auto end = good.find_first_of(",}", colon);
  for (const std::string bad : {"-5.0", "null", "\"x\"", "1e300"}) {
    std::string text = good;
    text.replace(colon + 1, end - colon - 1, " " + bad);
    const std::string file = Write(dir / "bad.json", text);
    const std::string cmp = (dir / "cmp").string();
    const Outcome r = Run("envelope-compare " + out + "/envelope.json " + file + " --out " + cmp);
    INFO(bad << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK(Has(r.output, file));
    CHECK(Has(r.output, "cells[0].impulse_max_Ns"));
    CHECK_FALSE(fs::exists(cmp));
  }
}

TEST_CASE("A campaign named '..', a robot base that is no spec and an empty robot are refused") {
  const auto dir = Scratch("campaign");
  std::string smoke = ReadText(kSmoke);
  // Absolute paths: the copies live elsewhere.
  for (std::string::size_type at; (at = smoke.find("../spec/")) != std::string::npos;)
    smoke.replace(at, 8, kRoot + "/spec/");
  auto with = [&](const std::string& from, const std::string& to, const std::string& name) {
    std::string text = smoke;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return Write(dir / name, text);
  };
  const auto name_at = smoke.find("name: ");
  REQUIRE(name_at != std::string::npos);
  const std::string name_line = smoke.substr(name_at, smoke.find('\n', name_at) - name_at);
  const auto robot_at = smoke.find("robot: ");
  REQUIRE(robot_at != std::string::npos);
  const std::string robot_line = smoke.substr(robot_at, smoke.find('\n', robot_at) - robot_at);
  Write(dir / "list.yaml", "- 1\n- 2\n");
  Write(dir / "empty.yaml", "");
  const std::vector<Bad> cases = {
      {"validate " + with(name_line, "name: '..'", "dotdot.yaml"), "key 'name'"},
      {"validate " + with(name_line, "name: '.'", "dot.yaml"), "key 'name'"},
      {"validate " + with(robot_line, "robot: {file: /etc/passwd, override: {mass_kg: 5}}", "passwd.yaml"), "/etc/passwd"},
      {"validate " + with(robot_line, "robot: {file: " + (dir / "list.yaml").string() + ", override: {mass_kg: 5}}",
                          "list_base.yaml"),
       "list.yaml"},
      {"validate " + with(robot_line, "robot: {file: " + (dir / "empty.yaml").string() + ", override: {mass_kg: 5}}",
                          "empty_base.yaml"),
       "empty.yaml"},
      {"validate " + with(robot_line, "robot: {file: /dev/null}", "devnull.yaml"), "/dev/null"},
      {"validate " + with(robot_line, "robot: {}", "empty_robot.yaml"), "key 'robot'"},
  };
  for (const Bad& k : cases) ExpectRefused(k, dir / "out");
  const Outcome r = Run("run " + with(name_line, "name: '..'", "dotdot_run.yaml") + " --episodes 1 --quiet");
  CHECK(r.exit_code == 2);
}

TEST_CASE("stl check bounds what it reads from a trace: a huge field, NaN times, twice a column, CRLF lines") {
  const auto dir = Scratch("trace");
  const std::string formula = " --formula 'x > 0'";
  const std::string lf = Write(dir / "lf.csv", "time_s,x\n0,1\n0.5,2\n1,3\n");
  const Outcome good = Run("stl check " + lf + formula);
  INFO(good.output);
  REQUIRE(good.exit_code == 0);
  // CRLF lines read as the same trace (the verdict and every printed number but the file name).
  const std::string crlf = Write(dir / "crlf.csv", "time_s,x\r\n0,1\r\n0.5,2\r\n1,3\r\n");
  const Outcome c = Run("stl check " + crlf + formula);
  INFO(c.output);
  CHECK(c.exit_code == 0);
  std::string expect = good.output;
  expect.replace(expect.find(lf), lf.size(), crlf);
  CHECK(c.output == expect);
  // A 4 MB field: refused at the line limit; the message quotes at most a few dozen bytes.
  const std::string big = Write(dir / "big.csv", "time_s,x\n0," + std::string(4u << 20, '1') + "\n");
  const Outcome b = Run("stl check " + big + formula);
  CHECK(b.exit_code == 2);
  CHECK(Has(b.output, big));
  CHECK(b.output.size() < 1000);
  const std::string field = Write(dir / "field.csv", "time_s,x\n0," + std::string(5000, '1') + "\n");
  const Outcome f = Run("stl check " + field + formula);
  CHECK(f.exit_code == 2);
  CHECK(Has(f.output, field + ":2"));
  CHECK(f.output.size() < 1000);
  const std::string word = Write(dir / "word.csv", "time_s,x\n0," + std::string(200, 'a') + "\n");
  const Outcome w = Run("stl check " + word + formula);
  CHECK(w.exit_code == 2);
  CHECK(Has(w.output, "(200 bytes)"));
  const std::string nan = Write(dir / "nan.csv", "time_s,x\n0,1\nnan,2\n1,3\n");
  const Outcome n = Run("stl check " + nan + formula);
  INFO(n.output);
  CHECK(n.exit_code == 2);
  CHECK(Has(n.output, nan + ":3"));
  const std::string twice = Write(dir / "twice.csv", "time_s,x,x\n0,1,-1\n0.5,2,-2\n1,3,-3\n");
  const Outcome t = Run("stl check " + twice + formula);
  INFO(t.output);
  CHECK(t.exit_code == 2);
  CHECK(Has(t.output, "'x' appears twice"));
  const Outcome dev = Run("stl check /dev/zero" + formula);
  CHECK(dev.exit_code == 2);
  CHECK(Has(dev.output, "/dev/zero"));
}
