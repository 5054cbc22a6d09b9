#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "store/result.h"

using namespace gaitproof;

namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("A result sent between MPI ranks reads back bit for bit, non-finite values included") {
  EpisodeResult r;
  r.index = 41;
  r.seed = 18446744073709551615ull;
  r.params = {{"pushes", nlohmann::json::array({{{"t_s", 4.8}, {"force_N", {0.1, -1.0 / 3.0, 2e-310}}}})}};
  r.fell = true;
  r.t_fall_s = 5.0 + 1.0 / 7.0;
  r.fall_reason = "com_height";
  r.status = "ok";
  r.steps = 12;
  r.sim_time_s = 5.152;
  r.terminated_early = true;
  r.figures = {{"mean_step_s", 0.8000000000000002}};
  r.wall_time_s = 0.0123456789;
  r.origin = {{"kind", "falsify"}, {"evaluation", 3}};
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
  CHECK(b.params == r.params);
  CHECK(b.seed == r.seed);
}
