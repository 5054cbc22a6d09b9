#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "report/envelope_report.h"

using namespace gaitproof;

namespace {

/// An envelope record of `nd` directions x `np` phases whose boundary is f(direction, phase).
nlohmann::json Envelope(int nd, int np, double (*f)(double, double)) {
  nlohmann::json cells = nlohmann::json::array();
  for (int j = 0; j < np; ++j)
    for (int i = 0; i < nd; ++i) {
      const double th = 360.0 * i / nd, ph = static_cast<double>(j) / np;
      cells.push_back({{"direction_deg", th}, {"phase", ph}, {"impulse_max_Ns", f(th, ph)},
                       {"impulse_fail_Ns", f(th, ph) + 0.01}, {"monotone", true}, {"episodes", 5}});
    }
  return {{"directions", nd}, {"phases", np}, {"resolution_Ns", 0.01}, {"max_impulse_Ns", 4.8},
          {"duration_s", 0.05}, {"episodes", 5 * nd * np}, {"cells", cells}};
}

double Lipm(double th, double ph) { return 1.0 + 0.5 * std::cos(th * M_PI / 180.0) + ph; }
double Twice(double th, double ph) { return 2.0 * Lipm(th, ph); }

}  // namespace

TEST_CASE("Two envelopes are compared on the cells they share: overlaid figures and ratios per cell") {
  const auto a = Envelope(72, 8, Lipm);   // 72 x 8
  const auto b = Envelope(24, 4, Twice);  // 24 x 4: every cell also in the 72 x 8 grid
  const EnvelopeComparison c = CompareEnvelopes(a, "lipm", "a.json", b, "gtx3", "b.json");
  CHECK(c.common_cells == 96);
  CHECK(c.median_ratio == Approx(2.0));
  std::istringstream csv(c.csv);
  std::string line;
  std::getline(csv, line);
  CHECK(line == "direction_deg,phase,lipm_impulse_max_Ns,gtx3_impulse_max_Ns,ratio");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    CHECK(line.substr(line.rfind(',') + 1) == "2");
  }
  CHECK(rows == 96);
  // One polar figure per shared phase, both boundaries in each.
  std::size_t figures = 0;
  for (std::size_t at = c.html.find("<figure>"); at != std::string::npos; at = c.html.find("<figure>", at + 1)) ++figures;
  CHECK(figures == 4);
  CHECK(c.html.find("lipm: survived") != std::string::npos);
  CHECK(c.html.find("gtx3: survived") != std::string::npos);
}

TEST_CASE("Envelopes that share no cell, or a record that is not an envelope, are refused naming the file") {
  const auto a = Envelope(24, 4, Lipm);
  const auto b = Envelope(5, 3, Lipm);  // directions 0, 72, ...: only 0 deg at phase 0 is shared
  CHECK(CompareEnvelopes(a, "a", "a.json", b, "b", "b.json").common_cells == 1);
  const auto c = Envelope(7, 3, Lipm);
  nlohmann::json shifted = c;
  for (auto& cell : shifted["cells"]) cell["phase"] = cell["phase"].get<double>() + 0.1;
  CHECK_THROWS_WITH(CompareEnvelopes(a, "a", "a.json", shifted, "b", "b.json"), Catch::Contains("b.json") && Catch::Contains("no cell"));
  CHECK_THROWS_WITH(CompareEnvelopes(a, "a", "a.json", nlohmann::json{{"cells", 3}}, "b", "b.json"),
                    Catch::Contains("b.json") && Catch::Contains("not an envelope"));
}
