// `certify` on purpose-built databases: 0 failures in 3,000 episodes meets a 1e-3 bound at 95 %
// (p_U = 9.98e-4, docs/monitors.md §5.1); one failure neither meets it nor shows it exceeded
// (inconclusive: 4,742 − 3,000 more failure-free episodes would meet it); 20 failures show it
// exceeded (p_L > 1e-3).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "report/certify.h"
#include "stats/stats.h"
#include "report/test_fixtures.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {
bool Never(std::int64_t) { return false; }

std::string WriteText(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = (fs::path(dir) / name).string();
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("certify meets with 0 failures in 3000 episodes against 1e-3, is inconclusive with one, fails with 20") {
  const std::string dir_ok = FreshDir("certify_ok");
  const std::string db_ok =
      BuildDb(dir_ok, 3000, 5, Never, Never, SyntheticConfig(3000, 5, 1e-3, 1e-3));
  std::ostringstream out_ok;
  CHECK(RunCertify({db_ok, "", false, {}}, out_ok) == 0);
  CHECK(out_ok.str().find("CERTIFIED") != std::string::npos);
  CHECK(out_ok.str().find("9.98e-04") != std::string::npos);  // 0 in 3000 at 95 %

  const std::string dir_bad = FreshDir("certify_bad");
  const std::string db_bad = BuildDb(
      dir_bad, 3000, 5, [](std::int64_t i) { return i == 1234; }, Never,
      SyntheticConfig(3000, 5, 1e-3, 1e-3));
  std::ostringstream table;
  CHECK(RunCertify({db_bad, "", false, {}}, table) == kExitInconclusive);
  CHECK(table.str().find("NOT YET DECIDED") != std::string::npos);
  CHECK(table.str().find("inconclusive") != std::string::npos);
  CHECK(table.str().find("NOT CERTIFIED") == std::string::npos);
  CHECK(table.str().find(">= 1742") != std::string::npos);

  std::ostringstream js;
  CHECK(RunCertify({db_bad, "", true, {}}, js) == kExitInconclusive);
  const auto j = nlohmann::json::parse(js.str());
  CHECK(j["passed"] == false);
  CHECK(j["decision"] == "inconclusive");
  CHECK(j["confidence"] == 0.95);
  REQUIRE(j["requirements"].size() == 2);
  const auto& fall = j["requirements"][1];
  CHECK(fall["id"] == "FALL-01");
  CHECK(fall["k"] == 1);
  CHECK(fall["n"] == 3000);
  CHECK(fall["meets"] == false);
  CHECK(fall["decision"] == "inconclusive");
  CHECK(fall["lower_bound"].get<double>() == stats::ClopperPearsonLower(1, 3000, 0.95));
  CHECK(fall["lower_bound"].get<double>() < 1e-3);
  // The fewest failures in 3000 whose lower bound exceeds 1e-3.
  const std::int64_t k_fail = fall["failures_to_fail"].get<std::int64_t>();
  CHECK(stats::ClopperPearsonLower(k_fail, 3000, 0.95) > 1e-3);
  CHECK(stats::ClopperPearsonLower(k_fail - 1, 3000, 0.95) <= 1e-3);
  CHECK(fall["upper_bound"].get<double>() == stats::ClopperPearsonUpper(1, 3000, 0.95));
  CHECK(fall["upper_bound"].get<double>() > 1e-3);
  CHECK(fall["episodes_still_needed"] == 4742 - 3000);
  CHECK(j["requirements"][0]["meets"] == true);
  CHECK(j["requirements"][0]["episodes_still_needed"] == 0);
  CHECK(j["requirements"][0]["decision"] == "meets");

  const std::string dir_fail = FreshDir("certify_fail");
  const std::string db_fail = BuildDb(
      dir_fail, 3000, 5, [](std::int64_t i) { return i % 150 == 7; }, Never, SyntheticConfig(3000, 5, 1e-3, 1e-3));
  std::ostringstream failed;
  CHECK(RunCertify({db_fail, "", false, {}}, failed) == 1);
  CHECK(failed.str().find("NOT CERTIFIED") != std::string::npos);
  CHECK(failed.str().find("FAILS") != std::string::npos);
  CHECK(stats::ClopperPearsonLower(20, 3000, 0.95) > 1e-3);
}

TEST_CASE("certify --spec overrides the stored requirement set") {
  const std::string dir = FreshDir("certify_spec");
  const std::string db = BuildDb(
      dir, 3000, 5, [](std::int64_t i) { return i == 1234; }, Never,
      SyntheticConfig(3000, 5, 1e-3, 1e-3));
  const std::string loose = WriteText(dir, "loose.yaml",
                                      "confidence: 0.95\nrequirements:\n"
                                      "  - {id: FALL-01, monitor: fall, max_failure_probability: 0.01}\n");
  std::ostringstream out;
  CHECK(RunCertify({db, loose, true, {}}, out) == 0);
  const auto j = nlohmann::json::parse(out.str());
  CHECK(j["requirements"].size() == 1);
  CHECK(j["requirements_origin"] == loose);
  // A stricter confidence leaves the same counts undecided: p_U(1, 3000) at 99.9 % > 0.002, and
  // one failure is far from showing the bound exceeded.
  const std::string strict = WriteText(dir, "strict.yaml",
                                       "confidence: 0.999\nrequirements:\n"
                                       "  - {id: FALL-01, monitor: fall, max_failure_probability: 0.002}\n");
  std::ostringstream out2;
  CHECK(RunCertify({db, strict, false, {}}, out2) == kExitInconclusive);
}

TEST_CASE("certify refuses bad input with an InputError naming the file") {
  const std::string dir = FreshDir("certify_errors");
  const std::string db = BuildDb(dir, 20, 5, Never, Never);
  std::ostringstream out;
  auto message_of = [&](const CertifyOptions& o) {
    try {
      RunCertify(o, out);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const std::string missing = (fs::path(dir) / "missing.db").string();
  CHECK(message_of({missing, "", false, {}}).find("missing.db") != std::string::npos);
  const std::string not_db = WriteText(dir, "not_a.db", "this is not SQLite");
  CHECK(message_of({not_db, "", false, {}}).find("not_a.db") != std::string::npos);
  const std::string bad_yaml = WriteText(dir, "bad.yaml", "confidence: [unclosed\n");
  CHECK(message_of({db, bad_yaml, false, {}}).find("bad.yaml") != std::string::npos);
  const std::string unknown_key = WriteText(
      dir, "typo.yaml", "confidence: 0.95\nrequirements:\n  - {id: FALL-01, monitor: fall, max_failure_probabilty: 0.01}\n");
  CHECK(message_of({db, unknown_key, false, {}}).find("typo.yaml") != std::string::npos);
  const std::string other = WriteText(
      dir, "other.yaml", "requirements:\n  - {id: CP-01, monitor: capture_point_bounded}\n");
  CHECK(message_of({db, other, false, {}}).find("CP-01") != std::string::npos);
  CHECK(message_of({db, (fs::path(dir) / "nope.yaml").string(), false, {}}).find("nope.yaml") !=
        std::string::npos);
}
