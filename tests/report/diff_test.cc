// `diff`: two runs of the same scenarios paired by index, the agreement table and McNemar, the
// triage of a disagreeing pair from its traces, another protocol refused by name.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "core/error.h"
#include "report/diff.h"
#include "stats/stats.h"
#include "report/test_fixtures.h"

using namespace gaitproof;
using namespace gaitproof::testing;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kEpisodes = 200;
bool FallsA(std::int64_t i) { return i % 10 == 0 || i % 10 == 1; }  // 40
bool FallsB(std::int64_t i) { return i % 10 == 1 || i % 10 == 2 || i % 10 == 3; }  // 60
bool Never(std::int64_t) { return false; }

nlohmann::json OnPlant(const std::string& plant) {
  nlohmann::json c = SyntheticConfig(kEpisodes, 9);
  c["plant"] = plant;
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

const std::vector<std::string> kColumns = {"t", "lambda", "L_y", "L_x", "y_offset", "x_offset", "step_count",
                                           "foot_x_W", "foot_y_W", "cp_x_W", "cp_y_W", "com_x_W", "com_y_W",
                                           "push_x_N", "push_y_N"};

/// A walk with an exchange every 0.8 s (`late`: from the 7th exchange on, 0.35 s earlier), steps
/// 0.05 m forward, alternating ±0.05 m laterally; the capture point along x at 0.0625 m/s plus
/// `cp_offset(t)` in y. `clamp_step`: the step whose lateral command sits at the step width's
/// maximum (0.16 m) for its whole duration.
Trace Walk(bool early, const std::function<double(double)>& cp_offset, int clamp_step = -1) {
  std::vector<double> exchanges;
  for (int k = 1; k <= 12; ++k) exchanges.push_back(0.8 * k - (early && k >= 7 ? 0.35 : 0.0));
  Trace tr;
  tr.columns = kColumns;
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.008 * k;
    int step = 0;
    while (step < static_cast<int>(exchanges.size()) && exchanges[static_cast<std::size_t>(step)] <= t + 1e-9) ++step;
    const double lambda = step % 2 == 0 ? 1.0 : -1.0;
    const double ly = step == clamp_step ? lambda * 0.16 : lambda * 0.10;
    const double fx = 0.05 * step, fy = step % 2 == 0 ? -0.05 : 0.05;
    tr.rows.push_back({t, lambda, ly, 0.05, 0.0, 0.0, static_cast<double>(step), fx, fy, 0.0625 * t,
                       cp_offset(t), 0.0625 * t, 0.0, t >= 4.8 && t < 4.85 ? 5.0 : 0.0, 0.0});
  }
  return tr;
}

std::optional<LimitsSpec> Limits() {
  LimitsSpec l;
  l.zmp_x_m = {-0.03, 0.03};
  l.zmp_y_m = {-0.015, 0.015};
  l.step_width_m = {0.06, 0.16};
  l.step_length_max_m = 0.12;
  return l;
}
const std::optional<LimitsSpec> kLimits = Limits();

EpisodeDigest Digest(std::int64_t i, bool fell, double t_fall = 0.0) {
  EpisodeDigest d;
  d.index = i;
  d.status = EpisodeStatus::kOk;
  d.fell = fell;
  d.survived = !fell;
  if (fell) {
    d.t_fall_s = t_fall;
    d.fall_reason = "tilt";
  }
  AppliedPush p;
  p.t_s = 4.8;
  d.pushes.push_back(p);
  return d;
}

}  // namespace

TEST_CASE("diff: the agreement table and McNemar count the paired episodes") {
  const std::string da = FreshDir("diff_a"), db = FreshDir("diff_b");
  const std::string a = BuildDb(da, kEpisodes, 9, FallsA, Never, OnPlant("lipm"));
  const std::string b = BuildDb(db, kEpisodes, 9, FallsB, Never, OnPlant("gtx3"));
  const Diff d = MakeDiff(AnalyzeDatabase(a), AnalyzeDatabase(b));
  CHECK(d.paired.size() == kEpisodes);
  CHECK(d.plant_a == "lipm");
  CHECK(d.plant_b == "gtx3");
  REQUIRE(d.rows.size() == 2);
  const AgreementRow& fall = d.rows[1];
  CHECK(fall.id == "FALL-01");
  CHECK(fall.both_fail == 20);     // i mod 10 == 1
  CHECK(fall.only_a_fails == 20);  // 0
  CHECK(fall.only_b_fails == 40);  // 2, 3
  CHECK(fall.both_pass == 120);
  const auto want = stats::McNemarExact(40, 20);
  CHECK(fall.mcnemar.p_two_sided == Approx(want.p_two_sided));
  CHECK(fall.mcnemar.p_greater == Approx(want.p_greater));
  CHECK(fall.only_a.front() == 0);
  CHECK(fall.only_b.front() == 2);
  CHECK(d.survival.only_b_fails == 40);
  CHECK(d.disagreeing == 60);
  // The plant differs, and that is said.
  bool plant_said = false;
  for (const auto& line : d.differences) plant_said = plant_said || line.find("plant") != std::string::npos;
  CHECK(plant_said);
  const auto j = DiffToJson(d);
  CHECK(j["format"] == "gaitproof-diff-1");
  CHECK(j["requirements"][1]["only_b_fails"] == 40);
}

TEST_CASE("diff: databases of other scenarios are refused, naming the key") {
  const std::string da = FreshDir("diff_p_a"), db = FreshDir("diff_p_b");
  const std::string a = BuildDb(da, kEpisodes, 9, FallsA, Never);
  nlohmann::json other = SyntheticConfig(kEpisodes, 10);
  const std::string b = BuildDb(db, kEpisodes, 10, FallsA, Never, other);
  const std::string msg = MessageOf([&] { MakeDiff(AnalyzeDatabase(a), AnalyzeDatabase(b)); });
  CHECK(msg.find("do not run the same scenarios") != std::string::npos);
  CHECK(msg.find("seed") != std::string::npos);
}

TEST_CASE("diff: the triage finds the first differing gait event and the capture points' divergence") {
  auto zero = [](double) { return 0.0; };
  SECTION("a step later on one side") {
    const Trace a = Walk(false, zero), b = Walk(true, [](double t) { return t > 5.5 ? 0.1 : 0.0; });
    const TriageResult r = TriagePair(a, b, Digest(3, false), Digest(3, true, 6.5), kLimits, kLimits, 4.8, 4.8, {});
    CHECK(r.first_kind == "step time");
    REQUIRE(r.first_t_s);
    CHECK(*r.first_t_s == Approx(5.25).margin(0.009));  // step 7: 5.6 s against 5.25 s
    REQUIRE(r.cp_divergence_s);
    CHECK(*r.cp_divergence_s == Approx(5.504).margin(0.009));
    CHECK(r.fell_b);
    CHECK_FALSE(r.fell_a);
  }
  SECTION("the same steps, a clamp hit on one side only") {
    const Trace a = Walk(false, zero), b = Walk(false, zero, 7);
    const TriageResult r = TriagePair(a, b, Digest(4, false), Digest(4, true, 7.0), kLimits, kLimits, 4.8, 4.8, {});
    CHECK(r.first_kind == "clamp hit");
    CHECK(r.first_detail.find("step width at its maximum") != std::string::npos);
    REQUIRE(r.first_t_s);
    CHECK(*r.first_t_s == Approx(5.6).margin(0.009));
    CHECK_FALSE(r.cp_divergence_s);
  }
  SECTION("nothing differs but the outcome") {
    const Trace a = Walk(false, zero), b = Walk(false, zero);
    const TriageResult r = TriagePair(a, b, Digest(5, false), Digest(5, true, 7.5), kLimits, kLimits, 4.8, 4.8, {});
    CHECK(r.first_kind == "fall");
    REQUIRE(r.first_t_s);
    CHECK(*r.first_t_s == Approx(7.5));
  }
  SECTION("events before the first push are not compared") {
    const Trace a = Walk(false, zero), b = Walk(false, zero, 2);  // a clamp at 1.6-2.4 s only on B
    const TriageResult r = TriagePair(a, b, Digest(6, false), Digest(6, false), kLimits, kLimits, 4.8, 4.8, {});
    CHECK(r.first_kind == "none");
  }
}

TEST_CASE("diff: the command replays the disagreeing pairs and writes diff.json and diff.html") {
  const std::string da = FreshDir("diff_run_a"), db = FreshDir("diff_run_b"), out = FreshDir("diff_run_out");
  const std::string a = BuildDb(da, 40, 9, FallsA, Never, OnPlant("lipm"));
  const std::string b = BuildDb(db, 40, 9, FallsB, Never, OnPlant("gtx3"));
  std::vector<std::pair<std::string, std::int64_t>> replayed;
  std::mutex m;
  DiffTraceProvider provider = [&](const std::string& path, std::int64_t i) {
    std::lock_guard<std::mutex> lock(m);
    replayed.emplace_back(path, i);
    return Walk(path == b, [](double) { return 0.0; });
  };
  DiffOptions o;
  o.a_db = a;
  o.b_db = b;
  o.out_dir = out;
  o.threads = 2;
  std::ostringstream text;
  CHECK(RunDiff(o, provider, text) == 0);
  // Disagreeing: i mod 10 in {0, 2, 3}: 12 of 40, each replayed on both sides.
  CHECK(replayed.size() == 24);
  const auto j = nlohmann::json::parse([&] {
    std::ifstream in(out + "/diff.json");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }());
  CHECK(j["triage"]["triaged"] == 12);
  CHECK(j["triage"]["episodes"][0]["a"]["replay"] == "gaitproof replay " + a + " --episode 0 --trace episode_0.csv");
  CHECK(j["triage"]["groups"][0]["first_event"] == "step time");
  std::ifstream in(out + "/diff.html");
  std::stringstream html;
  html << in.rdbuf();
  CHECK(html.str().find("<svg") != std::string::npos);
  CHECK(html.str().find("gaitproof replay " + b + " --episode 0") != std::string::npos);

  o.triage_limit = 3;
  replayed.clear();
  CHECK(RunDiff(o, provider, text) == 0);
  CHECK(replayed.size() == 6);
}
