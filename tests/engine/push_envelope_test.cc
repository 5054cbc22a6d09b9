#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "engine/campaign.h"
#include "engine/engine_test_util.h"
#include "engine/episode.h"
#include "engine/push_envelope.h"
#include "engine/scenario.h"

using namespace gaitproof;
using gaitproof::testing::ScratchDir;
using gaitproof::testing::WriteCampaign;

namespace {

/// 4 directions (0, 90, 180, 270 deg) x 2 phases (0, 0.5); cell (i, j) = 1 + i + 10 j.
EnvelopeGrid SmallGrid() {
  EnvelopeGrid g;
  g.directions = 4;
  g.phases = 2;
  g.duration_s = 0.05;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) g.impulse_Ns.push_back(1.0 + i + 10.0 * j);
  return g;
}

/// The envelope.json `gaitproof envelope` writes, for the grid.
nlohmann::json EnvelopeJson(const EnvelopeGrid& g) {
  nlohmann::json cells = nlohmann::json::array();
  for (int j = 0; j < g.phases; ++j)
    for (int i = 0; i < g.directions; ++i)
      cells.push_back({{"direction_deg", 360.0 * i / g.directions},
                       {"phase", static_cast<double>(j) / g.phases},
                       {"impulse_max_Ns", g.At(i, j)},
                       {"impulse_fail_Ns", g.At(i, j) + 0.01},
                       {"monotone", true}});
  return {{"directions", g.directions}, {"phases", g.phases}, {"resolution_Ns", 0.01}, {"max_impulse_Ns", 4.8},
          {"duration_s", g.duration_s}, {"episodes", 10}, {"cells", cells}};
}

void WriteJson(const std::filesystem::path& p, const nlohmann::json& j) {
  std::ofstream out(p);
  out << j.dump(1);
}

/// A LIPM campaign with one envelope-relative push per episode, drawing from `envelope`.
std::string EnvelopeCampaignFile(const std::filesystem::path& dir, const std::string& name, const std::string& envelope,
                                 const std::string& trigger = "{every: gait_cycle, from_s: 4.8, until_s: 5.0}",
                                 const std::string& pulse = "0.05") {
  return WriteCampaign(dir, name + ".yaml",
                       "name: " + name + "\nplant: lipm\ncontroller: {kind: capture_step, period_s: 0.008}\n"
                       "gait: [{until_s: 20.0, vx_mps: 0.0625}]\nduration_s: 8.0\nepisodes: 4\nseed: 7\n"
                       "faults:\n  - channel: push.com\n    trigger: " + trigger + "\n"
                       "    impulse_envelope: {file: " + envelope + ", k: {uniform: [0.5, 1.5]}}\n"
                       "    direction_deg: {uniform: [0, 360]}\n    pulse_s: " + pulse + "\n");
}

std::string LoadError(const std::string& file) {
  try {
    (void)LoadCampaign(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Envelope boundary interpolates bilinearly between hand-computed cells") {
  const EnvelopeGrid g = SmallGrid();
  // On the cells.
  CHECK(g.Boundary(0.0, 0.0) == Approx(1.0));
  CHECK(g.Boundary(90.0, 0.0) == Approx(2.0));
  CHECK(g.Boundary(270.0, 0.5) == Approx(14.0));
  // Along a direction: halfway between 90 (2) and 180 (3) at phase 0.
  CHECK(g.Boundary(135.0, 0.0) == Approx(2.5));
  // Along the phase: a quarter, between 1 (phase 0) and 11 (phase 0.5) at 0 deg.
  CHECK(g.Boundary(0.0, 0.125) == Approx(3.5));
  // Both: at 45 deg, phase 0.25: mean of 1, 2, 11, 12.
  CHECK(g.Boundary(45.0, 0.25) == Approx(6.5));
  // (1-0.25)(1-0.5)*2 + 0.25*(1-0.5)*3 + (1-0.25)*0.5*12 + 0.25*0.5*13 at 112.5 deg, phase 0.25.
  CHECK(g.Boundary(112.5, 0.25) == Approx(0.375 * 2 + 0.125 * 3 + 0.375 * 12 + 0.125 * 13));
  // Past the last grid phase the last row holds.
  CHECK(g.Boundary(90.0, 0.75) == Approx(12.0));
  CHECK(g.Boundary(90.0, 0.999) == Approx(12.0));
}

TEST_CASE("Envelope boundary is periodic in the direction") {
  const EnvelopeGrid g = SmallGrid();
  // Between 270 (4) and 360 = 0 (1).
  CHECK(g.Boundary(315.0, 0.0) == Approx(2.5));
  CHECK(g.Boundary(360.0, 0.0) == Approx(1.0));
  CHECK(g.Boundary(-45.0, 0.0) == Approx(2.5));
  CHECK(g.Boundary(405.0, 0.5) == Approx(g.Boundary(45.0, 0.5)));
  CHECK(g.Boundary(-720.0 + 135.0, 0.25) == Approx(g.Boundary(135.0, 0.25)));
}

TEST_CASE("Envelope file validation names the key that is wrong") {
  const EnvelopeGrid g = SmallGrid();
  auto error = [](const nlohmann::json& j) {
    try {
      (void)EnvelopeGrid::FromEnvelopeJson(j, "env.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error(EnvelopeJson(g)).empty());
  nlohmann::json j = EnvelopeJson(g);
  j["cells"].erase(3);
  CHECK_THAT(error(j), Catch::Contains("env.json") && Catch::Contains("cells") && Catch::Contains("expected 8 cells"));
  j = EnvelopeJson(g);
  std::swap(j["cells"][0], j["cells"][4]);
  CHECK_THAT(error(j), Catch::Contains("cells[0].phase"));
  j = EnvelopeJson(g);
  j["cells"][2]["impulse_max_Ns"] = -1.0;
  CHECK_THAT(error(j), Catch::Contains("impulse_Ns[2]") && Catch::Contains(">= 0"));
  j = EnvelopeJson(g);
  j.erase("duration_s");
  CHECK_THAT(error(j), Catch::Contains("duration_s"));
  j = EnvelopeJson(g);
  j["directions"] = 0;
  CHECK_THAT(error(j), Catch::Contains("directions"));
  CHECK_THAT(error(nlohmann::json::array()), Catch::Contains("envelope.json"));
}

TEST_CASE("A campaign's envelope-relative push holds the envelope's content and round-trips") {
  const auto dir = ScratchDir("push_envelope_campaign");
  WriteJson(dir / "env.json", EnvelopeJson(SmallGrid()));
  const Campaign c = LoadCampaign(EnvelopeCampaignFile(dir, "env-push", "env.json"));
  const nlohmann::json j = ResolvedJson(c);
  const nlohmann::json& e = j["faults"][0]["impulse_envelope"];
  CHECK_FALSE(e.contains("file"));
  CHECK(e["grid"]["impulse_Ns"] == nlohmann::json(SmallGrid().impulse_Ns));
  CHECK(e["phase"]["uniform"] == nlohmann::json({0.0, 0.5}));
  const Campaign back = LoadResolvedCampaign(j, "manifest");
  CHECK(ResolvedJson(back) == j);
  CHECK(ConfigHash(back) == ConfigHash(c));
  // A changed envelope is a changed protocol.
  EnvelopeGrid g2 = SmallGrid();
  g2.impulse_Ns[5] += 0.01;
  WriteJson(dir / "env2.json", EnvelopeJson(g2));
  const Campaign c2 = LoadCampaign(EnvelopeCampaignFile(dir, "env-push", "env2.json"));
  CHECK(ConfigHash(c2) != ConfigHash(c));
}

TEST_CASE("A bad envelope file or push is refused naming the file and the key") {
  const auto dir = ScratchDir("push_envelope_errors");
  nlohmann::json bad = EnvelopeJson(SmallGrid());
  bad["cells"].erase(0);
  WriteJson(dir / "bad.json", bad);
  std::string msg = LoadError(EnvelopeCampaignFile(dir, "a", "bad.json"));
  CHECK_THAT(msg, Catch::Contains("a.yaml") && Catch::Contains("impulse_envelope.file") && Catch::Contains("bad.json"));
  msg = LoadError(EnvelopeCampaignFile(dir, "b", "missing.json"));
  CHECK_THAT(msg, Catch::Contains("impulse_envelope.file") && Catch::Contains("missing.json"));
  {
    std::ofstream out(dir / "text.json");
    out << "not json";
  }
  CHECK_THAT(LoadError(EnvelopeCampaignFile(dir, "c", "text.json")), Catch::Contains("is not JSON"));
  WriteJson(dir / "env.json", EnvelopeJson(SmallGrid()));
  CHECK_THAT(LoadError(EnvelopeCampaignFile(dir, "d", "env.json", "{at_s: 5.0}")),
             Catch::Contains("faults[0].trigger") && Catch::Contains("every: step or every: gait_cycle"));
  CHECK_THAT(LoadError(EnvelopeCampaignFile(dir, "e", "env.json", "{every: gait_cycle, from_s: 4.8}", "0.1")),
             Catch::Contains("faults[0].pulse_s") && Catch::Contains("0.05 s"));
}

TEST_CASE("Envelope-relative pushes: same seed same scenarios and the impulse is k times the boundary") {
  const auto dir = ScratchDir("push_envelope_draws");
  WriteJson(dir / "env.json", EnvelopeJson(SmallGrid()));
  const Campaign a = LoadCampaign(EnvelopeCampaignFile(dir, "a", "env.json"));
  const Campaign b = LoadCampaign(EnvelopeCampaignFile(dir, "b", "env.json"));
  const EnvelopeGrid g = SmallGrid();
  bool phases_differ = false;
  double first_phase = -1.0;
  for (std::int64_t i = 0; i < 20; ++i) {
    SampledFaults sa(a, i), sb(b, i);
    const PushOccurrence oa = *sa.TriggeredPush(0, 0), ob = *sb.TriggeredPush(0, 0);
    CHECK(oa.values.force_W == ob.values.force_W);
    CHECK(oa.start.phase == ob.start.phase);
    REQUIRE(oa.values.envelope_k);
    CHECK(*oa.values.envelope_k == *ob.values.envelope_k);
    CHECK(oa.start.kind == PushStart::Kind::kPhase);
    CHECK(oa.start.phase >= 0.0);
    CHECK(oa.start.phase <= 0.5);
    CHECK(*oa.values.envelope_k >= 0.5);
    CHECK(*oa.values.envelope_k <= 1.5);
    const double dir_deg = std::atan2(oa.values.force_W.y(), oa.values.force_W.x()) * 180.0 / M_PI;
    CHECK(PushImpulse(oa.values) == Approx(*oa.values.envelope_k * g.Boundary(dir_deg, oa.start.phase)));
    CHECK(oa.values.force_W.z() == 0.0);
    if (first_phase < 0.0) first_phase = oa.start.phase;
    phases_differ = phases_differ || oa.start.phase != first_phase;
  }
  CHECK(phases_differ);
}

TEST_CASE("An envelope-relative push records its k and phase in the episode's drawn params and replays") {
  const auto dir = ScratchDir("push_envelope_episode");
  WriteJson(dir / "env.json", EnvelopeJson(SmallGrid()));
  const Campaign c = LoadCampaign(EnvelopeCampaignFile(dir, "ep", "env.json"));
  EpisodeRunner runner(c);
  EpisodeRequest q;
  q.index = 3;
  const EpisodeResult r = runner.Run(q);
  REQUIRE(r.params.pushes.size() == 1);
  const PushRecord& p = r.params.pushes[0];
  REQUIRE(p.envelope_k);
  const PushOccurrence o = *SampledFaults(c, 3).TriggeredPush(0, 0);
  CHECK(*p.envelope_k == *o.values.envelope_k);
  CHECK(p.impulse_Ns == Approx(PushImpulse(o.values)));
  CHECK(p.phase == Approx(o.start.phase).margin(1e-9));
  // The realised scenario replays to the same result.
  EpisodeRequest again;
  again.index = 3;
  again.scenario = ScenarioFromJson(r.scenario, "row");
  ValidateScenario(c, *again.scenario, "row");
  const EpisodeResult r2 = runner.Run(again);
  REQUIRE(r2.params.pushes.size() == 1);
  CHECK(r2.params.pushes[0].envelope_k == p.envelope_k);
  CHECK(r2.params.pushes[0].t_s == p.t_s);
  CHECK(r2.fell == r.fell);
}

TEST_CASE("Every shipped GTX-III campaign uses the robot's requirement set and every LIPM campaign walking.yaml") {
  const std::string root = std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/";
  int gtx3 = 0, lipm = 0;
  // campaigns/engines/ too: the same robot on MuJoCo, paired with the gtx3 campaigns by diff.
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    const YAML::Node n = YAML::LoadFile(entry.path().string());
    INFO(entry.path().string());
    const std::string plant = n["plant"] ? n["plant"].as<std::string>() : "lipm";
    const std::string req = n["requirements"].as<std::string>();
    const std::string up = entry.path().parent_path().filename() == "engines" ? "../../" : "../";
    if (plant == "gtx3" || plant == "gtx3_mujoco") {
      CHECK(req == up + "spec/requirements/walking_gtx3.yaml");
      ++gtx3;
    } else {
      CHECK(req == up + "spec/requirements/walking.yaml");
      ++lipm;
    }
  }
  CHECK(gtx3 >= 14);
  CHECK(lipm >= 14);
}

TEST_CASE("The stress campaigns' open-loop twins draw the closed loop's scenarios") {
  for (const std::string plant : {"lipm", "gtx3"}) {
    INFO(plant);
    const std::string root = std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/";
    const Campaign closed = LoadCampaign(root + "stress_" + plant + ".yaml");
    const Campaign open = LoadCampaign(root + "stress_" + plant + "_open_loop.yaml");
    CHECK(closed.controller.kind == "capture_step");
    CHECK(open.controller.kind == "open_loop");
    CHECK(ToJson(closed.faults) == ToJson(open.faults));
    CHECK(closed.seed == open.seed);
    for (std::int64_t i = 0; i < 200; ++i) {
      SampledFaults a(closed, i), b(open, i);
      const PushOccurrence oa = *a.TriggeredPush(0, 0), ob = *b.TriggeredPush(0, 0);
      CHECK(oa.values.force_W == ob.values.force_W);
      CHECK(oa.values.duration_s == ob.values.duration_s);
      CHECK(oa.start.phase == ob.start.phase);
      CHECK(oa.values.envelope_k == ob.values.envelope_k);
    }
  }
}
