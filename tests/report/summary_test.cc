// The campaign analysis and its summary files, on a purpose-built database.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "report/analysis.h"
#include "report/io.h"
#include "stats/stats.h"
#include "report/summary.h"
#include "report/test_fixtures.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {
// 200 episodes; falls when i mod 40 >= 36 (impulse >= 1.85 N·s): 20 falls; ZMP-01 fails at
// i mod 50 == 7 (episodes 7, 57, 107, 157) with margins −1, −2, −3, −4 mm.
bool Falls(std::int64_t i) { return i % 40 >= 36; }
bool ZmpFails(std::int64_t i) { return i % 50 == 7; }

std::vector<std::string> Leftovers(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) out.push_back(name);
  }
  return out;
}
}  // namespace

TEST_CASE("Analysis counts failures, worst margins, first violations and attributes falls") {
  const std::string dir = FreshDir("analysis");
  const std::string db = BuildDb(dir, 200, 11, Falls, ZmpFails);
  const CampaignAnalysis a = AnalyzeDatabase(db);
  CHECK(a.n == 200);
  CHECK(a.falls == 20);
  CHECK(a.survived == 180);
  CHECK(a.status_counts.at("ok") == 200);
  CHECK(a.status_counts.at("solver_failure") == 0);
  CHECK(a.status_counts.at("timeout") == 0);
  CHECK(a.unattributed_falls == 0);
  CHECK(a.confidence == 0.95);
  const auto ci = stats::ClopperPearsonInterval(180, 200, 0.95);
  CHECK(a.survival_interval.lo == ci.lo);
  CHECK(a.survival_interval.hi == ci.hi);
  REQUIRE(a.requirements.size() == 2);
  const RequirementSummary& zmp = a.requirements[0];
  CHECK(zmp.target.id == "ZMP-01");
  CHECK(zmp.k == 4);
  CHECK(zmp.n == 200);
  CHECK(zmp.failing_episodes == std::vector<std::int64_t>{7, 57, 107, 157});
  CHECK(zmp.worst_margin == Approx(-0.004));
  CHECK(zmp.worst_episode.value() == 157);
  CHECK(zmp.earliest_violation_s.value() == Approx(5.07));
  CHECK(zmp.earliest_violation_episode.value() == 7);
  CHECK(zmp.upper_bound == stats::ClopperPearsonUpper(4, 200, 0.95));
  CHECK(zmp.meets.value() == (zmp.upper_bound <= 0.01));
  const RequirementSummary& fall = a.requirements[1];
  CHECK(fall.k == 20);
  CHECK(fall.unit == "rad");
  CHECK_FALSE(fall.meets.value());
  CHECK(fall.decision == stats::Decision::kFails);  // p_L(20, 200) = 0.067 > 0.01
  CHECK(fall.lower_bound == stats::ClopperPearsonLower(20, 200, 0.95));
  CHECK(fall.still_needed.value() == stats::MinimumTrials(20, 0.01, 0.95).value() - 200);
  // The most negative normalised margin: the fall verdict (−0.2/0.785) of the first faller.
  CHECK(a.worst_episode.value() == 36);
  // Each fall is attributed to the episode's single push, which started before t_fall.
  const EpisodeDigest* e36 = a.Find(36);
  REQUIRE(e36 != nullptr);
  CHECK(e36->fall_push.value() == 0);
  CHECK(e36->pushes[0].impulse_Ns == Approx(1.85));
  CHECK(e36->pushes[0].direction_deg == Approx(static_cast<double>((37 * 36) % 360)));
  CHECK(a.Find(1000) == nullptr);
}

TEST_CASE("Impulse bins count episodes and attributed falls") {
  const std::string dir = FreshDir("bins");
  const std::string db = BuildDb(dir, 200, 11, Falls, ZmpFails);
  const CampaignAnalysis a = AnalyzeDatabase(db);
  const auto edges = ChooseImpulseEdges(a, 8);
  REQUIRE(edges.size() == 9);
  CHECK(edges.front() == 0.0);
  CHECK(edges.back() == Approx(2.0));  // J_max = 2.0 N·s is already a "nice" number
  const auto bins = CountImpulseBins(a, edges);
  REQUIRE(bins.size() == 8);
  std::int64_t n = 0, k = 0;
  for (const auto& b : bins) {
    n += b.n;
    k += b.k;
  }
  CHECK(n == 200);  // one push per episode
  CHECK(k == 20);
  CHECK(bins.back().k == 20);  // all falls come from pushes of 1.85–2.0 N·s
  for (std::size_t b = 0; b + 1 < bins.size(); ++b) CHECK(bins[b].k == 0);
  CHECK(BinOf(edges, -1.0) == 0);
  CHECK(BinOf(edges, 99.0) == 7);
  CHECK(BinOf(edges, 0.25) == 1);
}

TEST_CASE("A spec that names a requirement the database never judged is an input error") {
  const std::string dir = FreshDir("badspec");
  const std::string db = BuildDb(dir, 10, 3, Falls, ZmpFails);
  RequirementTargets t;
  t.origin = "spec.yaml";
  RequirementTarget r;
  r.id = "CP-01";
  r.monitor = "capture_point_bounded";
  r.max_failure_probability = 0.01;
  t.requirements.push_back(r);
  CHECK_THROWS_AS(AnalyzeDatabase(db, t), InputError);
  t.requirements[0].id = "FALL-01";  // right id, wrong monitor
  CHECK_THROWS_AS(AnalyzeDatabase(db, t), InputError);
  t.requirements[0].monitor = "fall";
  CHECK(AnalyzeDatabase(db, t).requirements.size() == 1);
}

TEST_CASE("Summary files carry the counts and are written atomically") {
  const std::string dir = FreshDir("summary");
  const std::string db = BuildDb(dir, 200, 11, Falls, ZmpFails);
  // A stale, half-written file from an earlier run is replaced whole.
  { std::ofstream(fs::path(dir) / "summary.json") << "{\"truncated"; }
  {
    auto store = ResultStore::Open(db, true);
    WriteSummaryFiles(*store, dir);
  }
  const auto j = nlohmann::json::parse(ReadWholeFile((fs::path(dir) / "summary.json").string()));
  CHECK(j["format"] == "gaitproof-summary-1");
  CHECK(j["campaign"]["name"] == "synthetic");
  CHECK(j["campaign"]["plant"] == "lipm");
  CHECK(j["provenance"]["config_hash"] == "hash-11");
  CHECK(j["provenance"]["code_version"] == "test");
  CHECK(j["complete"] == true);
  CHECK(j["episodes"]["n"] == 200);
  CHECK(j["episodes"]["status"]["ok"] == 200);
  CHECK(j["episodes"]["status"]["timeout"] == 0);
  CHECK(j["episodes"]["survived"] == 180);
  CHECK(j["episodes"]["survival_rate"].get<double>() == Approx(0.9));
  CHECK(j["requirements"][0]["id"] == "ZMP-01");
  CHECK(j["requirements"][0]["k"] == 4);
  CHECK(j["requirements"][0]["worst_episode"] == 157);
  CHECK(j["requirements"][0]["first_violation"]["earliest_episode"] == 7);
  CHECK(j["requirements"][1]["k"] == 20);
  CHECK(j["requirements"][1]["meets"] == false);
  const std::string md = ReadWholeFile((fs::path(dir) / "summary.md").string());
  CHECK(md.find("| ZMP-01 | zmp_in_support_polygon | 4 / 200 |") != std::string::npos);
  CHECK(md.find("| FALL-01 | fall | 20 / 200 |") != std::string::npos);
  CHECK(md.find("FAILS") != std::string::npos);
  CHECK(md.find("hash-11") != std::string::npos);
  CHECK(Leftovers(dir).empty());
}

TEST_CASE("A failed write leaves the old file and no temporary behind") {
  const std::string dir = FreshDir("atomic");
  const std::string target = (fs::path(dir) / "out.txt").string();
  WriteFileAtomically(target, "first version\n");
  CHECK(ReadWholeFile(target) == "first version\n");
  WriteFileAtomically(target, "second version\n");
  CHECK(ReadWholeFile(target) == "second version\n");
  // The target is a folder: the rename fails, the folder stays, the temporary is removed.
  const std::string blocked = (fs::path(dir) / "blocked").string();
  fs::create_directories(fs::path(blocked) / "inside");
  CHECK_THROWS_AS(WriteFileAtomically(blocked, "x"), RuntimeFailure);
  CHECK(fs::is_directory(blocked));
  CHECK(Leftovers(dir).empty());
  // A missing folder is refused before anything is written.
  CHECK_THROWS_AS(WriteFileAtomically((fs::path(dir) / "no" / "such.txt").string(), "x"),
                  RuntimeFailure);
  // Summary files into a path that is a regular file: refused, nothing created.
  const std::string db = BuildDb(dir, 5, 1, Falls, ZmpFails);
  auto store = ResultStore::Open(db, true);
  CHECK_THROWS_AS(WriteSummaryFiles(*store, target), RuntimeFailure);
  CHECK(ReadWholeFile(target) == "second version\n");
}
