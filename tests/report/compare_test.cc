// `compare`: a run against itself is no regression; a purpose-built weakened run (more falls at
// the same indices, weaker controller limits) is; different protocols are refused by name.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "report/compare.h"
#include "report/io.h"
#include "report/report.h"
#include "stats/stats.h"
#include "report/test_fixtures.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {
constexpr std::int64_t kEpisodes = 400;
// Baseline: falls for impulses >= 1.85 N·s (i mod 40 >= 36): 40 falls.
bool BaseFalls(std::int64_t i) { return i % 40 >= 36; }
// Weakened: also falls from 1.55 N·s (i mod 40 >= 30): 100 falls, a superset of the baseline's.
bool WeakFalls(std::int64_t i) { return i % 40 >= 30; }
bool Never(std::int64_t) { return false; }

nlohmann::json WeakConfig() {
  nlohmann::json c = SyntheticConfig(kEpisodes, 9);
  c["controller"] = {{"kind", "open_loop"}, {"period_s", 0.008}};
  c["robot"]["limits"]["zmp_y_m"] = {0.0, 0.0};
  return c;
}

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}
}  // namespace

TEST_CASE("compare: a run against itself is no regression") {
  const std::string dir = FreshDir("compare_self");
  const std::string db = BuildDb(dir, kEpisodes, 9, BaseFalls, Never);
  std::ostringstream out;
  CHECK(RunCompare({db, db, 0.05, ""}, out) == 0);
  CHECK(out.str().find("No significant regression") != std::string::npos);
  CHECK(fs::exists(fs::path(dir) / "compare.md"));
  CHECK(fs::exists(fs::path(dir) / "compare.html"));
  const Comparison c = Compare(LoadBaseline(db), AnalyzeDatabase(db), 0.05);
  CHECK_FALSE(c.regression);
  CHECK(c.shared_episodes == kEpisodes);
  CHECK(c.allowed_differences.empty());
  REQUIRE(c.rows.size() >= 2);
  for (const auto& r : c.rows) {
    CHECK(r.k_new == r.k_base);
    CHECK(r.newly_failing.empty());
    if (r.kind == "requirement") {
      REQUIRE(r.margin_shift);
      CHECK(r.margin_shift->pairs == kEpisodes);
      CHECK(r.margin_shift->test.n == 0);  // identical margins: every paired difference is 0
      CHECK(r.margin_shift->test.p_greater == 1.0);
    }
    CHECK(r.fisher.p_two_sided == Approx(1.0));
    CHECK(r.p_holm > 0.05);
  }
}

TEST_CASE("compare: a weakened run with more falls at the same indices is a regression") {
  const std::string dir_b = FreshDir("compare_base");
  const std::string dir_w = FreshDir("compare_weak");
  const std::string base = BuildDb(dir_b, kEpisodes, 9, BaseFalls, Never);
  const std::string weak = BuildDb(dir_w, kEpisodes, 9, WeakFalls, Never, WeakConfig());
  std::ostringstream out;
  CHECK(RunCompare({base, weak, 0.05, ""}, out) == 1);
  CHECK(out.str().find("REGRESSION") != std::string::npos);
  // Each newly failing episode is replayable from the printed command.
  CHECK(out.str().find("gaitproof replay " + weak + " --episode 30 --trace episode_30.csv") !=
        std::string::npos);

  const Comparison c = Compare(LoadBaseline(base), AnalyzeDatabase(weak), 0.05);
  CHECK(c.regression);
  // The controller and robot.limits differ, and that is allowed (and said).
  CHECK(c.allowed_differences.size() >= 2);
  const CompareRow& fall = c.rows[1];
  CHECK(fall.label == "FALL-01");
  CHECK(fall.k_base == 40);
  CHECK(fall.k_new == 100);
  CHECK(fall.fisher.p_greater == Approx(stats::FisherExact(100, 400, 40, 400).p_greater));
  CHECK(fall.fisher.p_greater < 1e-6);
  CHECK(fall.regression);
  CHECK(fall.newly_failing.size() == 60);
  CHECK(fall.newly_failing.front() == 30);
  CHECK(fall.newly_passing.empty());
  REQUIRE(fall.mcnemar.has_value());
  CHECK(fall.mcnemar->b == 60);
  CHECK(fall.mcnemar->c == 0);
  CHECK(fall.mcnemar->p_greater == Approx(std::pow(0.5, 60)));
  // Worst margins are unchanged here (−0.2 rad on both sides).
  CHECK(fall.worst_base.value() == Approx(fall.worst_new.value()));
  // ZMP-01 never fails: not a regression.
  CHECK_FALSE(c.rows[0].regression);
  // The impulse bins that gained falls are regressions after Holm, the others are not.
  bool bin_regression = false;
  for (const auto& r : c.rows)
    if (r.kind == "impulse bin" && r.regression) bin_regression = true;
  CHECK(bin_regression);
  const std::string md = ReadWholeFile((fs::path(dir_w) / "compare.md").string());
  CHECK(md.find("Holm") != std::string::npos);
  CHECK(md.find("60 episodes fail now that passed in the baseline") != std::string::npos);
  const std::string html = ReadWholeFile((fs::path(dir_w) / "compare.html").string());
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("<svg class=\"plot\"") != std::string::npos);
  // The reverse direction (tonight better than the baseline) is no regression.
  std::ostringstream rev;
  CHECK(RunCompare({weak, base, 0.05, FreshDir("compare_rev")}, rev) == 0);
}

TEST_CASE("compare against a committed baseline JSON gives the database's answer") {
  const std::string dir_b = FreshDir("compare_json_base");
  const std::string dir_w = FreshDir("compare_json_weak");
  const std::string base = BuildDb(dir_b, kEpisodes, 9, BaseFalls, Never);
  const std::string weak = BuildDb(dir_w, kEpisodes, 9, WeakFalls, Never, WeakConfig());
  const std::string json = (fs::path(dir_b) / "baseline.json").string();
  std::ostringstream log;
  RunReport({base, "", json}, nullptr, log);
  const auto j = nlohmann::json::parse(ReadWholeFile(json));
  CHECK(j["format"] == "gaitproof-baseline-1");
  CHECK(j["requirements"][1]["k"] == 40);
  CHECK(j["episodes"]["indices"] == nlohmann::json::array({nlohmann::json::array({0, kEpisodes - 1})}));
  CHECK(j["impulse_bins"]["bins"].size() == 8);

  const Comparison from_db = Compare(LoadBaseline(base), AnalyzeDatabase(weak), 0.05);
  const Comparison from_json = Compare(LoadBaseline(json), AnalyzeDatabase(weak), 0.05);
  REQUIRE(from_db.rows.size() == from_json.rows.size());
  for (std::size_t i = 0; i < from_db.rows.size(); ++i) {
    CHECK(from_db.rows[i].label == from_json.rows[i].label);
    CHECK(from_db.rows[i].fisher.p_greater == from_json.rows[i].fisher.p_greater);
    CHECK(from_db.rows[i].p_holm == from_json.rows[i].p_holm);
    CHECK(from_db.rows[i].newly_failing == from_json.rows[i].newly_failing);
  }
  std::ostringstream out;
  CHECK(RunCompare({json, weak, 0.05, ""}, out) == 1);
  CHECK(RunCompare({json, base, 0.05, FreshDir("compare_json_self")}, out) == 0);
}

TEST_CASE("compare refuses different protocols and names what differs") {
  const std::string dir_b = FreshDir("compare_proto_base");
  const std::string base = BuildDb(dir_b, 50, 9, BaseFalls, Never);
  std::ostringstream out;
  {
    nlohmann::json c = SyntheticConfig(50, 9);
    c["robot"]["mass_kg"] = 5.2;
    const std::string db = BuildDb(FreshDir("compare_proto_mass"), 50, 9, BaseFalls, Never, c);
    const std::string msg = MessageOf([&] { RunCompare({base, db, 0.05, ""}, out); });
    CHECK(msg.find("different protocols") != std::string::npos);
    CHECK(msg.find("robot.mass_kg: 4.8 vs 5.2") != std::string::npos);
  }
  {
    nlohmann::json c = SyntheticConfig(50, 9);
    c["faults"][0]["duration_s"] = 0.2;
    const std::string db = BuildDb(FreshDir("compare_proto_fault"), 50, 9, BaseFalls, Never, c);
    CHECK(MessageOf([&] { RunCompare({base, db, 0.05, ""}, out); }).find("faults[0].duration_s") !=
          std::string::npos);
  }
  {
    const std::string db = BuildDb(FreshDir("compare_proto_seed"), 50, 10, BaseFalls, Never);
    CHECK(MessageOf([&] { RunCompare({base, db, 0.05, ""}, out); }).find("seed: 9 vs 10") !=
          std::string::npos);
  }
  {
    nlohmann::json c = SyntheticConfig(50, 9);
    c["requirements"]["requirements"][0]["safety_margin_m"] = 0.01;  // a monitor parameter
    const std::string db = BuildDb(FreshDir("compare_proto_req"), 50, 9, BaseFalls, Never, c);
    CHECK(MessageOf([&] { RunCompare({base, db, 0.05, ""}, out); }).find("requirements[0].safety_margin_m") !=
          std::string::npos);
  }
  {
    nlohmann::json c = SyntheticConfig(50, 9);
    c["plant"] = "gtx3";
    c["gait"][0]["vx_mps"] = 0.1;
    const std::string db = BuildDb(FreshDir("compare_proto_plant"), 50, 9, BaseFalls, Never, c);
    const std::string msg = MessageOf([&] { RunCompare({base, db, 0.05, ""}, out); });
    CHECK(msg.find("plant: \"lipm\" vs \"gtx3\"") != std::string::npos);
    CHECK(msg.find("gait[0].vx_mps") != std::string::npos);
  }
  // A bound or a description is not protocol: same episodes, different judgement.
  {
    nlohmann::json c = SyntheticConfig(50, 9, 0.5, 0.5);
    c["description"] = "another description";
    const std::string db = BuildDb(FreshDir("compare_proto_bound"), 50, 9, BaseFalls, Never, c);
    CHECK(RunCompare({base, db, 0.05, ""}, out) == 0);
  }
}

TEST_CASE("compare refuses malformed baselines with an InputError naming the file") {
  const std::string dir = FreshDir("compare_bad");
  const std::string db = BuildDb(dir, 50, 9, BaseFalls, Never);
  std::ostringstream out;
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = (fs::path(dir) / name).string();
    std::ofstream(p) << text;
    return p;
  };
  const std::string not_json = write("not.json", "{ this is not json");
  CHECK(MessageOf([&] { RunCompare({not_json, db, 0.05, ""}, out); }).find("not.json") != std::string::npos);
  // A number too large for a double is the JSON library's out_of_range, not its parse_error.
  const std::string overflow = write("overflow.json", "{\"format\": \"gaitproof-baseline-1\", \"episodes\": 7e53381583}");
  CHECK(MessageOf([&] { RunCompare({overflow, db, 0.05, ""}, out); }).find("overflow.json: not valid JSON") !=
        std::string::npos);
  const std::string wrong = write("wrong.json", "{\"format\": \"something-else\"}");
  CHECK(MessageOf([&] { RunCompare({wrong, db, 0.05, ""}, out); }).find("format") != std::string::npos);
  // A genuine baseline with its protocol edited by hand no longer matches its hash.
  const std::string good = (fs::path(dir) / "good.json").string();
  RunReport({db, "", good}, nullptr, out);
  auto j = nlohmann::json::parse(ReadWholeFile(good));
  j["protocol"]["robot"]["mass_kg"] = 9.0;
  const std::string edited = write("edited.json", j.dump());
  CHECK(MessageOf([&] { RunCompare({edited, db, 0.05, ""}, out); }).find("protocol_hash") != std::string::npos);
  auto k = nlohmann::json::parse(ReadWholeFile(good));
  k["requirements"][1]["failing_episodes"] = {1, 2};
  const std::string counts = write("counts.json", k.dump());
  CHECK(MessageOf([&] { RunCompare({counts, db, 0.05, ""}, out); }).find("requirements[1].failing_episodes") !=
        std::string::npos);
  CHECK(MessageOf([&] { RunCompare({(fs::path(dir) / "absent.json").string(), db, 0.05, ""}, out); })
            .find("absent.json") != std::string::npos);
  CHECK(MessageOf([&] { RunCompare({good, (fs::path(dir) / "absent.db").string(), 0.05, ""}, out); })
            .find("absent.db") != std::string::npos);
  CHECK(MessageOf([&] { RunCompare({db, db, 1.5, ""}, out); }).find("alpha") != std::string::npos);
  auto m = nlohmann::json::parse(ReadWholeFile(good));
  m["requirements"][0]["episode_worst_margin"] = {0.1, 0.2};
  const std::string short_list = write("short.json", m.dump());
  CHECK(MessageOf([&] { RunCompare({short_list, db, 0.05, ""}, out); })
            .find("requirements[0].episode_worst_margin") != std::string::npos);
}

TEST_CASE("compare: paired margins show a shift when every episode fails on both sides") {
  // ZMP-01 fails in every episode of both runs, so its failure rate cannot move; tonight's
  // worst margins are 1 mm lower and its violations 10 ms longer in 3 of every 4 episodes
  // (0.05 % of a 20 s episode, 0.18 % of one that falls at 5.5 s).
  const auto always = [](std::int64_t) { return true; };
  const std::string dir_b = FreshDir("compare_shift_base");
  const std::string dir_t = FreshDir("compare_shift_tonight");
  const std::string base = BuildDb(dir_b, kEpisodes, 9, BaseFalls, always);
  const std::string worse = BuildDb(dir_t, kEpisodes, 9, BaseFalls, always, nullptr, [](EpisodeResult* r) {
    if (r->index % 4 == 3) return;
    r->verdicts[0].worst_margin -= 0.001;
    r->verdicts[0].violation_duration_s += 0.010;
  });
  const Comparison c = Compare(LoadBaseline(base), AnalyzeDatabase(worse), 0.05);
  REQUIRE(c.rows[0].label == "ZMP-01");
  const CompareRow& z = c.rows[0];
  CHECK(z.k_base == kEpisodes);
  CHECK(z.k_new == kEpisodes);
  CHECK_FALSE(z.regression);  // the gate judges failure rates only
  REQUIRE(z.margin_shift);
  REQUIRE(z.violation_shift);
  CHECK(z.margin_shift->pairs == kEpisodes);
  CHECK(z.margin_shift->test.n == 300);
  CHECK(z.margin_shift->median_change == Approx(-0.001).margin(1e-12));
  CHECK(z.margin_shift->test.p_greater < 1e-40);
  CHECK(z.violation_shift->median_change == Approx(0.010 / 20.0).margin(1e-12));  // most survive
  CHECK(z.violation_shift->test.p_greater < 1e-40);
  // FALL-01 did not move: no non-zero paired difference.
  REQUIRE(c.rows[1].margin_shift);
  CHECK(c.rows[1].margin_shift->test.n == 0);
  CHECK(c.rows[1].margin_shift->test.p_greater == 1.0);
  // The other way round nothing got worse.
  const Comparison back = Compare(LoadBaseline(worse), AnalyzeDatabase(base), 0.05);
  CHECK(back.rows[0].margin_shift->test.p_greater == Approx(1.0));
  CHECK(back.rows[0].margin_shift->median_change == Approx(0.001).margin(1e-12));
  // The baseline JSON carries the per-episode values: the same answer as the database.
  const std::string json = (fs::path(dir_b) / "baseline.json").string();
  std::ostringstream log;
  RunReport({base, "", json}, nullptr, log);
  const Comparison from_json = Compare(LoadBaseline(json), AnalyzeDatabase(worse), 0.05);
  CHECK(from_json.rows[0].margin_shift->test.p_greater == z.margin_shift->test.p_greater);
  CHECK(from_json.rows[0].violation_shift->median_change == z.violation_shift->median_change);
  const std::string md = CompareMarkdown(c, 20);
  CHECK(md.find("-0.001 m, ") != std::string::npos);
  CHECK(md.find("+0.05 pp, ") != std::string::npos);
  // A baseline written before the per-episode values existed still compares, without them.
  auto j = nlohmann::json::parse(ReadWholeFile(json));
  for (auto& r : j["requirements"]) {
    r.erase("episode_worst_margin");
    r.erase("episode_violation_fraction");
  }
  const std::string old_json = (fs::path(dir_b) / "old.json").string();
  std::ofstream(old_json) << j.dump();
  const Comparison from_old = Compare(LoadBaseline(old_json), AnalyzeDatabase(worse), 0.05);
  CHECK_FALSE(from_old.rows[0].margin_shift);
  CHECK(CompareMarkdown(from_old, 20).find("| — | — |") != std::string::npos);
}
