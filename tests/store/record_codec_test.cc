// The episode record's codec (store/record_codec.h): typed → JSON / SQLite → typed gives the
// same record, and the committed export lines read into the typed record and written again are
// the same bytes.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "store/record_codec.h"
#include "store/store.h"

using namespace gaitproof;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A record with every optional part of the format filled in.
EpisodeResult FullRecord(std::int64_t index) {
  EpisodeResult r;
  r.index = index;
  r.seed = 11;
  r.params.drawn = true;
  PushRecord a;
  a.fault = 2;
  a.t_s = 3.424;
  a.duration_s = 0.1;
  a.force_N = {3.407788416851384, -0.0, 1.0 / 3.0};
  a.impulse_Ns = 0.31626710328536495;
  a.support = "right";
  a.phase = 0.25638743228360794;
  a.step = 4;
  a.profile = "half_sine";
  PushRecord b = a;
  b.fault = 0;
  b.profile.reset();
  b.support = "left";
  b.plant_support = "right";
  b.plant_step = 3;
  r.params.pushes = {a, b};
  FaultRecord f0;
  f0.fault = 0;
  f0.channel = "push.com";
  f0.type = "push";
  f0.present = true;
  f0.t_open_s = f0.t_active_s = 1.6;
  f0.max_abs_effect = 13.15961470545958;
  FaultRecord f1;
  f1.fault = 1;
  f1.channel = "feedback.com";
  f1.type = "scale";
  f1.present = true;
  f1.value = std::vector<double>{1.0, 1.0, 0.9058458846939829, 0.9899156105972626};
  f1.t_open_s = 2.4;
  f1.max_abs_effect = kInf;  // stored as null with non_finite
  FaultRecord f2;
  f2.fault = 2;
  f2.channel = "command.zmp";
  f2.type = "off";
  r.params.faults = {f0, f1, f2};
  r.params.sweep = SweepRecord{1, index, {{"zmp_y", 0.015}, {"latency", 0.004}}};
  r.fell = true;
  r.t_fall_s = 5.640000000000004;
  r.fall_reason = "fallen reason=tilt";
  r.status = EpisodeStatus::kSolverFailure;
  r.steps = 6;
  r.sim_time_s = 5.64;
  r.terminated_early = true;
  r.figures.measured = true;
  r.figures.com_displacement_W_m = {0.293635853878874, -0.3153948586554653};
  r.figures.mean_speed_mps = 0.07640505460055502;
  r.figures.heading_change_rad = -0.0;
  r.figures.integrator_steps = 7346;
  r.figures.rhs_evaluations = 9221;
  r.figures.error = "non-finite plant state";
  Verdict v;
  v.requirement_id = "CP-01";
  v.monitor = "capture_point_bounded";
  v.passed = false;
  v.worst_margin = -0.5034811822181521;
  v.t_worst_s = 5.640000000000004;
  v.first_violation_s = 4.848000000000003;
  v.violation_duration_s = 0.8000000000000006;
  v.char_scale = 0.026014010750228987;
  v.n_samples = 705;
  v.reason = "diagnostics";
  r.verdicts = {v};
  r.wall_time_s = 0.25;
  r.origin = EpisodeOrigin{"falsify", std::nullopt, {{"optimizer", "cmaes"}, {"evaluation", index}}};
  r.scenario = {{"noise", {{"seed", 11}, {"index", index}}}, {"faults", nlohmann::json::array()}};
  return r;
}

/// Every field, non-finite values spelled out: equal strings are equal records.
std::string Fingerprint(const EpisodeResult& r) { return ResultToWire(r).dump(); }

std::string TempDb(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("gaitproof_codec_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p.string();
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("Status names are the stored strings, and nothing else parses") {
  for (EpisodeStatus s : {EpisodeStatus::kOk, EpisodeStatus::kSolverFailure, EpisodeStatus::kTimeout,
                          EpisodeStatus::kCrash})
    CHECK(ParseStatus(StatusName(s)) == s);
  CHECK(std::string(StatusName(EpisodeStatus::kSolverFailure)) == "solver_failure");
  CHECK_FALSE(ParseStatus("OK"));
  CHECK_THROWS_AS(StatusFromText("fine", "db: episode 3: column episodes.status"), InputError);
}

TEST_CASE("A typed record written to a results database reads back the same record") {
  const std::string path = TempDb("roundtrip.db");
  Manifest m;
  m.campaign_name = "codec";
  m.config_hash = "h";
  m.episodes = 3;
  EpisodeResult sampled = FullRecord(1);
  sampled.origin = EpisodeOrigin::Sampled(1);
  EpisodeResult lost;  // a timed-out row: nothing drawn, nothing measured
  lost.index = 2;
  lost.status = EpisodeStatus::kTimeout;
  lost.figures.error = "wall-clock budget exceeded";
  lost.origin = EpisodeOrigin::Sampled(2);
  lost.scenario = {{"faults", nlohmann::json::array()}};
  {
    auto store = ResultStore::Create(path, m);
    store->Write({FullRecord(0), sampled, lost});
  }
  auto store = ResultStore::Open(path, true);
  CHECK(Fingerprint(store->Read(0)) == Fingerprint(FullRecord(0)));
  CHECK(Fingerprint(store->Read(1)) == Fingerprint(sampled));
  CHECK(Fingerprint(store->Read(2)) == Fingerprint(lost));
  const EpisodeResult back = store->Read(0);
  REQUIRE(back.params.faults.size() == 3);
  CHECK(back.params.faults[1].max_abs_effect == kInf);
  CHECK_FALSE(back.params.faults[2].value);
  CHECK(back.params.pushes[1].plant_step == std::optional<std::int64_t>(3));
  CHECK(back.origin == FullRecord(0).origin);
  // The texts are today's format: keys sorted, a non-finite effect as null with its flag, a
  // row that measured nothing as its error alone.
  CHECK(FiguresText(lost.figures) == R"({"error":"wall-clock budget exceeded"})");
  CHECK(ParamsText(lost.params) == "{}");
  CHECK(OriginText(sampled.origin) == R"({"index":1,"kind":"sampled"})");
  const nlohmann::json f1 = ParamsToJson(back.params)["faults"][1];
  CHECK(f1.dump() ==
        R"({"channel":"feedback.com","fault":1,"max_abs_effect":null,"non_finite":true,"present":true,)"
        R"("t_active_s":null,"t_open_s":2.4,"type":"scale","value":[1.0,1.0,0.9058458846939829,0.9899156105972626]})");
  // Only a chosen episode's export carries its origin and scenario.
  CHECK(ResultToJson(back).contains("origin"));
  CHECK_FALSE(ResultToJson(store->Read(1)).contains("origin"));
  // The fault evidence is counted in SQL over the stored text.
  const std::vector<FaultTally> t = store->FaultTallies();
  REQUIRE(t.size() == 3);
  CHECK(t[0].present == 2);
  CHECK(t[1].effective == 0);
  CHECK(t[2].present == 0);
}

TEST_CASE("The committed export lines read into the typed record and write back byte for byte") {
  for (const char* name : {"smoke_lipm.export.jsonl", "faults_catalogue_lipm.8.export.jsonl"}) {
    std::size_t lines = 0;
    for (const std::string& line : Lines(std::string(GAITPROOF_SOURCE_DIR) + "/tests/engine/data/" + name)) {
      INFO(name << ": " << line.substr(0, 80));
      const nlohmann::json j = nlohmann::json::parse(line);
      // Each column on its own.
      CHECK(ParamsToJson(ParamsFromJson(j.at("params"), name)).dump() == j.at("params").dump());
      CHECK(FiguresToJson(FiguresFromJson(j.at("figures"), name)).dump() == j.at("figures").dump());
      // The whole line: an export line is a wire message without wall time, origin and scenario.
      nlohmann::json wire = j;
      wire["wall_time_s"] = 0.0;
      wire["origin"] = nullptr;
      wire["scenario"] = nullptr;
      const EpisodeResult r = ResultFromWire(wire);
      CHECK(ResultToJson(r).dump() == line);
      ++lines;
    }
    CHECK(lines > 0);
  }
}

TEST_CASE("A record of the wrong shape is refused naming where and the key") {
  const std::string where = "db: episode 4: column episodes.params_json";
  nlohmann::json params = ParamsToJson(FullRecord(4).params);
  params["pushes"][1].erase("phase");
  try {
    (void)ParamsFromJson(params, where);
    FAIL("accepted a push without its phase");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find(where) != std::string::npos);
    CHECK(msg.find("pushes[1].phase") != std::string::npos);
  }
  params = ParamsToJson(FullRecord(4).params);
  params["faults"][0]["present"] = "yes";
  CHECK_THROWS_AS(ParamsFromJson(params, where), InputError);
  CHECK_THROWS_AS(ParamsFromText("{\"pushes\": 3}", where), InputError);
  CHECK_THROWS_AS(FiguresFromText("[1, 2]", where), InputError);
  CHECK_THROWS_AS(OriginFromText("{\"index\": 2}", where), InputError);  // no kind
  CHECK_THROWS_AS(ParamsFromText("xx{", where), InputError);
  CHECK_FALSE(OriginFromText("null", where));
}
