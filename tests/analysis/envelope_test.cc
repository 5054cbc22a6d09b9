#include <catch2/catch.hpp>

#include "store/record_codec.h"
#include "engine/engine_test_util.h"  // ScratchDir

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "analysis/envelope.h"
#include "engine/episode.h"
#include "store/store.h"

using namespace gaitproof;

namespace {

EnvelopeCell Search(const std::function<bool(double)>& survives, double guess, bool warm, double max = 5.0,
                    double res = 0.01) {
  CellSearch s(guess, max, res, warm);
  int guard = 0;
  while (!s.done() && ++guard < 200) {
    const double J = s.next();
    s.Record(J, survives(J));
  }
  REQUIRE(guard < 200);
  EnvelopeCell c;
  s.Fill(&c);
  return c;
}

}  // namespace

TEST_CASE("Envelope bisection finds a monotone boundary to the resolution, cold or warm") {
  for (double t : {0.37, 1.234, 3.9}) {
    for (bool warm : {false, true}) {
      const double guess = warm ? t + 0.03 : 2.5;
      const EnvelopeCell c = Search([&](double J) { return J <= t; }, guess, warm);
      INFO("boundary " << t << (warm ? " warm" : " cold"));
      CHECK(c.monotone);
      CHECK(c.impulse_max_Ns <= t);
      CHECK(c.impulse_fail_Ns > t);
      CHECK(c.impulse_fail_Ns - c.impulse_max_Ns <= 0.01 + 1e-12);
      // Every survived evaluation lies below every fall (a monotone outcome).
      for (const auto& e : c.evaluations) CHECK(e.survived == (e.impulse_Ns <= t));
    }
  }
  // Warm starts near the boundary are cheap: within two resolutions of it, the guess, one step
  // of two resolutions, one bisection and the probe.
  const EnvelopeCell near = Search([](double J) { return J <= 1.0; }, 1.02, true);
  CHECK(near.evaluations.size() <= 6);
  for (double t : {0.1 + 0.2, 0.7, 1.1, 2.3, 4.4}) {
    for (double off : {-0.019, -0.004, 0.0, 0.006, 0.013}) {
      INFO("boundary " << t << ", guess off by " << off);
      const EnvelopeCell c = Search([&](double J) { return J <= t; }, t + off, true);
      CHECK(c.evaluations.size() <= 4);
      CHECK(c.impulse_max_Ns <= t);
      CHECK(c.impulse_fail_Ns > t);
      CHECK(c.impulse_fail_Ns - c.impulse_max_Ns <= 0.01 * (1 + 1e-9));
    }
  }
  // Nothing falls up to the maximum.
  const EnvelopeCell strong = Search([](double) { return true; }, 2.5, false);
  CHECK(strong.impulse_max_Ns == 5.0);
  CHECK(std::isinf(strong.impulse_fail_Ns));
}

TEST_CASE("Envelope bisection flags a non-monotone outcome and reports the first boundary") {
  // Survives up to 1 N·s, falls in (1, 1.4), survives again from 1.4 to 3.
  auto survives = [](double J) { return J <= 1.0 || (J >= 1.4 && J <= 3.0); };
  const EnvelopeCell c = Search(survives, 0.9, true);
  CHECK_FALSE(c.monotone);
  CHECK(c.impulse_max_Ns <= 1.0);
  CHECK(c.impulse_max_Ns >= 0.99);
  CHECK(c.impulse_fail_Ns > 1.0);
  CHECK(c.impulse_fail_Ns <= 1.01);
  bool harder_survived = false;
  for (const auto& e : c.evaluations) harder_survived = harder_survived || (e.survived && e.impulse_Ns > c.impulse_fail_Ns);
  CHECK(harder_survived);
}

TEST_CASE("A small LIPM envelope: one push per cell where asked, every episode stored and replayable") {
  const auto dir = gaitproof::testing::ScratchDir("envelope_small");
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  EnvelopeOptions o;
  o.directions = 4;
  o.phases = 2;
  o.resolution_Ns = 0.05;
  o.max_impulse_Ns = 3.0;
  o.run.progress = false;
  o.run.threads = 2;
  o.run.out_dir = dir.string();
  const EnvelopeResult r = RunEnvelope(c, o);
  REQUIRE(r.cells.size() == 8);
  std::ifstream csv(r.csv_path);
  std::string header;
  std::getline(csv, header);
  CHECK(header == "direction_deg,phase,impulse_max_Ns,impulse_fail_Ns,episodes,monotone");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  CHECK(lines == 8);

  auto store = ResultStore::Open(r.db_path, true);
  CHECK(store->Kind() == "envelope");
  CHECK(store->GetInfo("envelope").has_value());
  std::int64_t evaluated = 0;
  const Campaign stored = LoadResolvedCampaign(store->ReadManifest().config, "manifest");
  EpisodeRunner runner(stored);
  for (const EnvelopeCell& cell : r.cells) {
    evaluated += static_cast<std::int64_t>(cell.evaluations.size());
    CHECK(cell.impulse_max_Ns > 0.0);
    if (std::isfinite(cell.impulse_fail_Ns)) {
      CHECK(cell.impulse_fail_Ns - cell.impulse_max_Ns <= 0.05 + 1e-12);
    } else {
      CHECK(cell.impulse_max_Ns == 3.0);  // survived the largest impulse searched
    }
    for (const auto& e : cell.evaluations) {
      const EpisodeResult row = store->Read(e.row);
      CHECK(OriginToJson(row.origin)["direction_deg"].get<double>() == cell.direction_deg);
      CHECK(OriginToJson(row.origin)["phase"].get<double>() == cell.phase);
      CHECK(e.survived == !row.fell);
      // One push, in the cell's direction, at the cell's phase (step time 0.8 s, first trigger 1.6 s).
      REQUIRE(ParamsToJson(row.params)["pushes"].size() == 1);
      const nlohmann::json p = ParamsToJson(row.params)["pushes"][0];
      CHECK(p["t_s"].get<double>() == Approx(1.6 + 0.8 * cell.phase).margin(1e-9));
      CHECK(p["impulse_Ns"].get<double>() == Approx(e.impulse_Ns).margin(1e-9));
      const double az = std::atan2(p["force_N"][1].get<double>(), p["force_N"][0].get<double>()) * 180.0 / M_PI;
      CHECK(std::remainder(az - cell.direction_deg, 360.0) == Approx(0.0).margin(1e-9));
    }
    // The boundary episodes replay from their rows.
    for (const auto& e : cell.evaluations) {
      if (std::abs(e.impulse_Ns - cell.impulse_max_Ns) > 1e-12) continue;
      const EpisodeResult row = store->Read(e.row);
      EpisodeRequest q;
      q.index = row.index;
      q.scenario = ScenarioFromJson(row.scenario, "row");
      q.origin = OriginToJson(row.origin);
      CHECK(ResultToJson(runner.Run(q)).dump() == ResultToJson(row).dump());
    }
    CHECK(std::isfinite(cell.predicted_Ns));
  }
  CHECK(store->Count() == evaluated + 1);  // and the unpushed reference walk
  CHECK(std::filesystem::exists(r.json_path));
}

TEST_CASE("Envelope options out of range are refused naming the option") {
  const Campaign c = LoadCampaign(std::string(GAITPROOF_SOURCE_DIR) + "/campaigns/smoke_lipm.yaml");
  auto refused = [&](EnvelopeOptions o, const char* option) {
    CHECK_THROWS_WITH(EnvelopeCampaign(c, o, nullptr), Catch::Contains(option));
  };
  EnvelopeOptions o;
  o.directions = 0;
  refused(o, "--directions");
  o = {};
  o.phases = 0;
  refused(o, "--phases");
  o = {};
  o.resolution_Ns = 0.0;
  refused(o, "--resolution");
  o = {};
  o.max_impulse_Ns = -1.0;
  refused(o, "--max-impulse");
  o = {};
  o.duration_s = -0.1;
  refused(o, "--duration");
  Campaign calm = c;
  calm.faults.clear();
  CHECK_THROWS_WITH(EnvelopeCampaign(calm, EnvelopeOptions{}, nullptr), Catch::Contains("no push fault"));
  Campaign varied = c;
  varied.faults[0].push().pulse_s = Distribution::Uniform(0.04, 0.06);
  CHECK_THROWS_WITH(EnvelopeCampaign(varied, EnvelopeOptions{}, nullptr), Catch::Contains("--duration"));
}
