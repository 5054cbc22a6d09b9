#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "store/record_codec.h"

using namespace gaitproof;

namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("A result sent between MPI ranks reads back bit for bit, non-finite values included") {
  EpisodeResult r;
  r.index = 41;
  r.seed = 18446744073709551615ull;
  PushRecord p;
  p.t_s = 4.8;
  p.force_N = {0.1, -1.0 / 3.0, 2e-310};
  p.phase = std::numeric_limits<double>::quiet_NaN();
  r.params.drawn = true;
  r.params.pushes = {p};
  FaultRecord f;
  f.fault = 0;
  f.channel = "feedback.com";
  f.type = "bias";
  f.present = true;
  f.value = std::vector<double>{-std::numeric_limits<double>::infinity(), 0.25};
  f.max_abs_effect = std::numeric_limits<double>::infinity();
  r.params.faults = {f};
  r.fell = true;
  r.t_fall_s = 5.0 + 1.0 / 7.0;
  r.fall_reason = "com_height";
  r.status = EpisodeStatus::kCrash;
  r.steps = 12;
  r.sim_time_s = 5.152;
  r.terminated_early = true;
  r.figures.measured = true;
  r.figures.mean_step_time_s = 0.8000000000000002;
  r.figures.heading_change_rad = -std::numeric_limits<double>::infinity();
  r.figures.mean_speed_mps = std::numeric_limits<double>::quiet_NaN();
  r.figures.error = "why";
  r.wall_time_s = 0.0123456789;
  r.origin = EpisodeOrigin{"falsify", std::nullopt, {{"evaluation", 3}}};
  r.scenario = {{"noise", {{"seed", 2025}, {"index", 0}}}, {"faults", nlohmann::json::array()}};
  const double values[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(), -0.0, 0.1 + 0.2, 1e-320};
  for (double v : values) {
    Verdict d;
    d.requirement_id = "CP-01";
    d.monitor = "capture_point_bounded";
    d.passed = false;
    d.worst_margin = v;
    d.t_worst_s = 3.3;
    d.first_violation_s = v;
    d.violation_duration_s = 0.016;
    d.undefined_duration_s = 0.008;
    d.char_scale = 0.05;
    d.n_samples = 640;
    d.reason = "r";
    r.verdicts.push_back(d);
  }
  const nlohmann::json wire = nlohmann::json::parse(ResultToWire(r).dump());
  const EpisodeResult b = ResultFromWire(wire);
  CHECK(ResultToJson(b).dump() == ResultToJson(r).dump());
  CHECK(b.origin == r.origin);
  CHECK(b.scenario == r.scenario);
  CHECK(SameBits(b.wall_time_s, r.wall_time_s));
  REQUIRE(b.t_fall_s);
  CHECK(SameBits(*b.t_fall_s, *r.t_fall_s));
  REQUIRE(b.verdicts.size() == r.verdicts.size());
  for (std::size_t i = 0; i < r.verdicts.size(); ++i) {
    INFO(i);
    const double w = r.verdicts[i].worst_margin, got = b.verdicts[i].worst_margin;
    CHECK((std::isnan(w) ? std::isnan(got) : SameBits(w, got)));
    CHECK((std::isnan(w) ? std::isnan(*b.verdicts[i].first_violation_s) : SameBits(*b.verdicts[i].first_violation_s, w)));
    CHECK(b.verdicts[i].n_samples == 640);
    CHECK(b.verdicts[i].passed == false);
  }
  CHECK(ParamsToJson(b.params, Doubles::kWire) == ParamsToJson(r.params, Doubles::kWire));  // NaN != NaN as a value
  CHECK(b.status == EpisodeStatus::kCrash);
  REQUIRE(b.params.faults.size() == 1);
  CHECK(b.params.faults[0].max_abs_effect == std::numeric_limits<double>::infinity());
  CHECK(b.params.faults[0].value == f.value);
  CHECK(std::isnan(b.params.pushes[0].phase));
  CHECK(SameBits(b.params.pushes[0].force_N[2], 2e-310));
  CHECK(b.figures.heading_change_rad == -std::numeric_limits<double>::infinity());
  CHECK(std::isnan(b.figures.mean_speed_mps));
  CHECK(b.figures.error == r.figures.error);
  CHECK(b.seed == r.seed);
}
