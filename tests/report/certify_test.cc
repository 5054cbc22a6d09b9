// `certify` on purpose-built databases: 0 failures in 3,000 episodes meets a 1e-3 bound at 95 %
// (p_U = 9.98e-4, docs/monitors.md §5.1); one failure does not, and needs 4,742 − 3,000 more.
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

TEST_CASE("certify passes with 0 failures in 3000 episodes against 1e-3 and fails with one") {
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
  CHECK(RunCertify({db_bad, "", false, {}}, table) == 1);
  CHECK(table.str().find("NOT CERTIFIED") != std::string::npos);
  CHECK(table.str().find("FAILS") != std::string::npos);
  CHECK(table.str().find(">= 1742") != std::string::npos);

  std::ostringstream js;
  CHECK(RunCertify({db_bad, "", true, {}}, js) == 1);
  const auto j = nlohmann::json::parse(js.str());
  CHECK(j["passed"] == false);
  CHECK(j["confidence"] == 0.95);
  REQUIRE(j["requirements"].size() == 2);
  const auto& fall = j["requirements"][1];
  CHECK(fall["id"] == "FALL-01");
  CHECK(fall["k"] == 1);
  CHECK(fall["n"] == 3000);
  CHECK(fall["meets"] == false);
  CHECK(fall["upper_bound"].get<double>() == stats::ClopperPearsonUpper(1, 3000, 0.95));
  CHECK(fall["upper_bound"].get<double>() > 1e-3);
  CHECK(fall["episodes_still_needed"] == 4742 - 3000);
  CHECK(j["requirements"][0]["meets"] == true);
  CHECK(j["requirements"][0]["episodes_still_needed"] == 0);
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
  // A stricter confidence turns the same counts into a failure: p_U(1, 3000) at 99.9 % > 0.002.
  const std::string strict = WriteText(dir, "strict.yaml",
                                       "confidence: 0.999\nrequirements:\n"
                                       "  - {id: FALL-01, monitor: fall, max_failure_probability: 0.002}\n");
  std::ostringstream out2;
  CHECK(RunCertify({db, strict, false, {}}, out2) == 1);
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
