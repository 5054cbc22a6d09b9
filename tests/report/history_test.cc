// `history append` and `history report`: builds recorded and compared with the build before,
// campaigns of different names kept apart, a damaged history refused and left as it was.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "report/history.h"
#include "report/test_fixtures.h"
#include "store/history_store.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kEpisodes = 200;
bool BaseFalls(std::int64_t i) { return i % 40 >= 36; }  // 20 of 200
bool WeakFalls(std::int64_t i) { return i % 40 >= 28; }  // 60 of 200, a superset

/// A synthetic run of campaign `name` created at `created` (so each is a distinct run).
std::string Run(const std::string& dir, const std::string& name, const std::string& created, std::uint64_t seed,
                const std::function<bool(std::int64_t)>& fell) {
  Manifest m;
  m.campaign_name = name;
  m.config = SyntheticConfig(kEpisodes, seed);
  m.config["name"] = name;
  m.config_hash = "hash-" + name + "-" + std::to_string(seed);
  m.code_version = "v-" + created;
  m.episodes = kEpisodes;
  m.seed = seed;
  m.created_utc = created;
  fs::create_directories(dir);
  const std::string path = (fs::path(dir) / "results.db").string();
  fs::remove(path);
  auto store = ResultStore::Create(path, m);
  std::vector<EpisodeResult> batch;
  for (std::int64_t i = 0; i < kEpisodes; ++i) batch.push_back(SyntheticEpisode(i, seed, fell(i), false));
  store->Write(batch);
  store->MarkComplete();
  return path;
}

std::string Created(int build) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "2026-01-%02dT03:00:00Z", build);
  return buf;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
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

TEST_CASE("history: a weakened build is flagged there and the regression dates from it") {
  const std::string dir = FreshDir("history_flag");
  const std::string hist = (fs::path(dir) / "history.db").string();
  std::ostringstream out;
  for (int b = 1; b <= 8; ++b) {
    const std::string db = Run(dir + "/b" + std::to_string(b), "smoke", Created(b), 7, b >= 5 ? WeakFalls : BaseFalls);
    REQUIRE(RunHistoryAppend({hist, {db}, false}, out) == 0);
  }
  const auto entries = HistoryStore::OpenReadOnly(hist)->ReadAll();
  REQUIRE(entries.size() == 8);
  const auto series = AnalyzeHistory(entries, 0.01);
  REQUIRE(series.size() == 1);
  const auto& s = series[0];
  for (const auto& p : s.points) {
    INFO("build " << p.entry.build);
    CHECK(p.regression == (p.entry.build == 5));
    if (p.entry.build > 1) {
      CHECK(p.comparable);
      CHECK(p.paired);  // same seed: the episodes are the same scenarios
    }
  }
  REQUIRE(s.regression_since);
  CHECK(*s.regression_since == 5);
  // Build 5's survival row: 20 → 60 falls, the 40 new ones listed (paired), none newly passing.
  const auto& row5 = s.points[4].rows[0];
  CHECK(row5.label == "survival");
  CHECK(row5.k_prev == 20);
  CHECK(row5.k == 60);
  CHECK(row5.newly_failing.size() == 40);
  CHECK(row5.newly_passing.empty());
  REQUIRE(row5.mcnemar);
  CHECK(row5.mcnemar->b == 40);
  // Failure age: an episode failing since build 1 (i mod 40 = 39) and one since build 5 (28).
  bool old_seen = false, new_seen = false;
  for (const auto& a : s.ages) {
    if (a.requirement != "FALL-01") continue;
    if (a.episode == 39) { CHECK(a.since_build == 1); CHECK(a.builds == 8); old_seen = true; }
    if (a.episode == 28) { CHECK(a.since_build == 5); CHECK(a.builds == 4); new_seen = true; }
  }
  CHECK(old_seen);
  CHECK(new_seen);

  const std::string page_dir = dir + "/page";
  std::ostringstream rep;
  CHECK(RunHistoryReport({hist, page_dir, 0.01, 60, {}}, rep) == 0);  // the latest build is not flagged
  const std::string html = Bytes(page_dir + "/nightly.html");
  CHECK(html.find("REGRESSION in effect since build 5") != std::string::npos);
  CHECK(html.find("build 5 (<code>v-" + Created(5) + "</code>): first build of a regression") != std::string::npos);
  CHECK(html.find("<svg") != std::string::npos);
  CHECK(html.find("<script") == std::string::npos);
  const auto json = nlohmann::json::parse(Bytes(page_dir + "/nightly.json"));
  CHECK(json["campaigns"][0]["flagged_builds"] == nlohmann::json::array({5}));
}

TEST_CASE("history: the latest build flagged makes the report exit 1, with its newly failing episodes and replay commands") {
  const std::string dir = FreshDir("history_latest");
  const std::string hist = (fs::path(dir) / "history.db").string();
  std::ostringstream out;
  const std::string a = Run(dir + "/a", "smoke", Created(1), 7, BaseFalls);
  const std::string b = Run(dir + "/b", "smoke", Created(2), 7, WeakFalls);
  RunHistoryAppend({hist, {a}, false}, out);
  RunHistoryAppend({hist, {b}, false}, out);
  std::ostringstream rep;
  CHECK(RunHistoryReport({hist, dir + "/page", 0.01, 60, {}}, rep) == 1);
  const std::string html = Bytes(dir + "/page/nightly.html");
  CHECK(html.find("gaitproof replay " + fs::absolute(b).lexically_normal().string() + " --episode 28") != std::string::npos);
  if (!ReplayPagesAvailable()) {
    CHECK(html.find("href=\"replay/") == std::string::npos);
    return;
  }
  // Without --replay-pages the command for the linked pages is printed; with it, the pages are
  // asked for before the page is written: the 40 newly failing episodes first, capped at 20.
  CHECK(rep.str().find("replay pages (linked from nightly.html): gaitproof replay ") != std::string::npos);
  std::vector<std::pair<std::vector<std::int64_t>, std::string>> asked;
  HistoryReportOptions o{hist, dir + "/page2", 0.01, 60, {}};
  o.write_replay_pages = [&](const ReplayLinks& links, const std::string& folder) {
    CHECK_FALSE(fs::exists(dir + "/page2/nightly.html"));
    CHECK(links.db() == fs::absolute(b).lexically_normal().string());
    asked.push_back({links.episodes(), folder});
  };
  std::ostringstream rep2;
  CHECK(RunHistoryReport(o, rep2) == 1);
  CHECK(rep2.str().find("replay pages (linked from") == std::string::npos);
  REQUIRE(asked.size() == 1);
  CHECK(asked[0].second == (fs::path(dir + "/page2") / "replay" / "smoke").string());
  REQUIRE(asked[0].first.size() == 20);
  for (std::int64_t e : asked[0].first) CHECK(WeakFalls(e));
  CHECK(asked[0].first.front() == 28);  // the first newly failing episode (i mod 40 = 28..35)
  const std::string html2 = Bytes(dir + "/page2/nightly.html");
  std::set<std::string> hrefs;
  for (auto p = html2.find("href=\"replay/"); p != std::string::npos; p = html2.find("href=\"replay/", p + 1))
    hrefs.insert(html2.substr(p + 6, html2.find('"', p + 6) - p - 6));
  std::set<std::string> expected;
  for (std::int64_t e : asked[0].first) expected.insert("replay/smoke/" + ReplayPageFileName(e));
  CHECK(hrefs == expected);
}

TEST_CASE("history: runs of the same code at fresh seeds are compared unpaired and not flagged") {
  const std::string dir = FreshDir("history_aa");
  const std::string hist = (fs::path(dir) / "history.db").string();
  std::ostringstream out;
  for (int b = 1; b <= 3; ++b)
    RunHistoryAppend({hist, {Run(dir + "/b" + std::to_string(b), "smoke", Created(b), 100 + b, BaseFalls)}, false}, out);
  const auto series = AnalyzeHistory(HistoryStore::OpenReadOnly(hist)->ReadAll(), 0.01);
  REQUIRE(series.size() == 1);
  for (const auto& p : series[0].points) {
    CHECK_FALSE(p.regression);
    if (p.entry.build > 1) {
      CHECK(p.comparable);
      CHECK_FALSE(p.paired);
      for (const auto& r : p.rows) CHECK(r.newly_failing.empty());
    }
  }
}

TEST_CASE("history: a run of another campaign name is kept apart, and a run recorded twice is recorded once") {
  const std::string dir = FreshDir("history_apart");
  const std::string hist = (fs::path(dir) / "history.db").string();
  std::ostringstream out;
  const std::string a1 = Run(dir + "/a1", "smoke", Created(1), 7, BaseFalls);
  const std::string o1 = Run(dir + "/o1", "other", Created(1), 7, WeakFalls);
  const std::string a2 = Run(dir + "/a2", "smoke", Created(2), 7, BaseFalls);
  RunHistoryAppend({hist, {a1, o1}, false}, out);
  RunHistoryAppend({hist, {a2, a1}, false}, out);
  CHECK(out.str().find("already recorded in build 1") != std::string::npos);
  const auto entries = HistoryStore::OpenReadOnly(hist)->ReadAll();
  CHECK(entries.size() == 3);
  const auto series = AnalyzeHistory(entries, 0.01);
  REQUIRE(series.size() == 2);
  CHECK(series[0].campaign == "other");
  CHECK(series[0].points.size() == 1);
  CHECK(series[1].campaign == "smoke");
  CHECK(series[1].points.size() == 2);
  // "other" fails more than "smoke" but is never compared with it.
  for (const auto& s : series) CHECK_FALSE(s.regression_since);
}

TEST_CASE("history: a damaged or foreign history database is refused by name and left as it was") {
  const std::string dir = FreshDir("history_corrupt");
  const std::string db = Run(dir + "/r", "smoke", Created(1), 7, BaseFalls);
  std::ostringstream out;

  const std::string garbage = dir + "/garbage.db";
  { std::ofstream(garbage) << "this is not a database, just forty-odd bytes of text\n"; }
  const std::string before = Bytes(garbage);
  std::string msg = MessageOf([&] { RunHistoryAppend({garbage, {db}, false}, out); });
  CHECK(msg.find(garbage) != std::string::npos);
  CHECK(msg.find("not a gaitproof history database") != std::string::npos);
  CHECK(Bytes(garbage) == before);

  // A results database given as the history: SQLite, but not a history.
  const std::string results_before = Bytes(db);
  msg = MessageOf([&] { RunHistoryAppend({db, {db}, false}, out); });
  CHECK(msg.find("not a gaitproof history database") != std::string::npos);
  CHECK(Bytes(db) == results_before);

  // A history whose pages were damaged after it was written.
  const std::string hist = dir + "/history.db";
  RunHistoryAppend({hist, {db}, false}, out);
  std::string bytes = Bytes(hist);
  REQUIRE(bytes.size() > 4096);
  for (std::size_t i = 100; i < bytes.size(); i += 7) bytes[i] = static_cast<char>(0x5a);
  { std::ofstream(hist, std::ios::binary) << bytes; }
  msg = MessageOf([&] { RunHistoryReport({hist, dir + "/page", 0.01, 60, {}}, out); });
  CHECK(msg.find(hist) != std::string::npos);
  msg = MessageOf([&] { RunHistoryAppend({hist, {db}, false}, out); });
  CHECK(msg.find(hist) != std::string::npos);
  CHECK(Bytes(hist) == bytes);
  CHECK_FALSE(fs::exists(dir + "/page/nightly.html"));
}

TEST_CASE("history: a bad results database records nothing of the build") {
  const std::string dir = FreshDir("history_bad_input");
  const std::string hist = (fs::path(dir) / "history.db").string();
  const std::string good = Run(dir + "/g", "smoke", Created(1), 7, BaseFalls);
  std::ostringstream out;
  const std::string msg = MessageOf([&] { RunHistoryAppend({hist, {good, dir + "/absent.db"}, false}, out); });
  CHECK(msg.find(dir + "/absent.db") != std::string::npos);
  CHECK_FALSE(fs::exists(hist));
}

TEST_CASE("history: the builds table shows each requirement's certification, inconclusive apart from FAILS") {
  const std::string dir = FreshDir("history_decisions");
  const std::string hist = (fs::path(dir) / "history.db").string();
  std::ostringstream out;
  // FALL-01 allowed 0.01: 20 falls in 200 fail it (p_L = 0.067); 1 in 200 neither meets it
  // (p_U = 0.023) nor fails it (p_L = 2.6e-4).
  const std::string a = Run(dir + "/a", "smoke", Created(1), 7, BaseFalls);
  const std::string b = Run(dir + "/b", "smoke", Created(2), 8, [](std::int64_t i) { return i == 5; });
  RunHistoryAppend({hist, {a}, false}, out);
  RunHistoryAppend({hist, {b}, false}, out);
  std::ostringstream rep;
  RunHistoryReport({hist, dir + "/page", 0.01, 60, {}}, rep);
  const std::string html = Bytes(dir + "/page/nightly.html");
  CHECK(html.find("<span class=\"fail\">FAILS</span>") != std::string::npos);
  CHECK(html.find("<span class=\"open\">inconclusive</span>") != std::string::npos);
  const auto store = HistoryStore::OpenReadOnly(hist);
  const auto entries = store->ReadAll();
  REQUIRE(entries.size() == 2);
  CHECK(entries[1].summary["requirements"][1]["decision"] == "inconclusive");
  CHECK(entries[0].summary["requirements"][1]["decision"] == "fails");
}

TEST_CASE("history: nightly.html leads with what regressed and which gate caught it, on build axes of whole builds") {
  const std::string dir = FreshDir("history_lead");
  const std::string hist = (fs::path(dir) / "history.db").string();
  std::ostringstream out, rep;
  RunHistoryAppend({hist, {Run(dir + "/a", "smoke", Created(1), 7, BaseFalls)}, false}, out);
  CHECK(RunHistoryReport({hist, dir + "/one", 0.01, 60, {}}, rep) == 0);
  const std::string one = Bytes(dir + "/one/nightly.html");
  CHECK(one.find("id=\"verdict\">Nothing regressed") != std::string::npos);
  // One build: its axis ticks at 1 only, never at 0.6 … 1.4.
  CHECK(one.find("text-anchor=\"middle\">1</text>") != std::string::npos);
  CHECK(one.find("text-anchor=\"middle\">0.8</text>") == std::string::npos);
  CHECK(one.find("text-anchor=\"middle\">1.2</text>") == std::string::npos);
  RunHistoryAppend({hist, {Run(dir + "/b", "smoke", Created(2), 7, WeakFalls)}, false}, out);
  CHECK(RunHistoryReport({hist, dir + "/two", 0.01, 60, {}}, rep) == 1);
  const std::string two = Bytes(dir + "/two/nightly.html");
  const std::size_t lead = two.find("id=\"verdict\"");
  const std::size_t first_series = two.find("<h2");
  REQUIRE(lead != std::string::npos);
  CHECK(lead < first_series);
  const std::string verdict = two.substr(lead, first_series - lead);
  CHECK(verdict.find("REGRESSED in 1 of 1") != std::string::npos);
  CHECK(verdict.find("<b>smoke</b>, build 2: caught by the failure-rate gate") != std::string::npos);
  CHECK(verdict.find("FALL-01") != std::string::npos);
  CHECK(verdict.find("no configured key") != std::string::npos);  // the same configuration: a change of code
  CHECK(two.find("text-anchor=\"middle\">1.5</text>") == std::string::npos);
}
