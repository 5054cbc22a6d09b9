#include <catch2/catch.hpp>

#include "report/analysis.h"

using namespace gaitproof;

TEST_CASE("The protocol holds the options of the plant that ran, not another plant's") {
  nlohmann::json c = {{"plant", "lipm"},
                      {"lipm", {{"integrator", "cvode"}, {"rtol", 1e-9}}},
                      {"robot", {{"mass_kg", 4.8}, {"limits", {{"t_eps_s", 0.02}}},
                                 {"multibody", {{"servo", {{"kp", 30.9}}}}}}},
                      {"gait", nlohmann::json::array()},
                      {"seed", 1}};
  const std::string base = ProtocolHash(ProtocolOf(c));
  nlohmann::json other_multibody = c;
  other_multibody["robot"]["multibody"]["servo"]["kp"] = 100.0;
  CHECK(ProtocolHash(ProtocolOf(other_multibody)) == base);
  nlohmann::json other_limits = c;
  other_limits["robot"]["limits"]["t_eps_s"] = 0.05;
  CHECK(ProtocolHash(ProtocolOf(other_limits)) == base);
  nlohmann::json other_tolerance = c;
  other_tolerance["lipm"]["rtol"] = 1e-6;
  CHECK(ProtocolHash(ProtocolOf(other_tolerance)) != base);
  nlohmann::json other_mass = c;
  other_mass["robot"]["mass_kg"] = 5.0;
  CHECK(ProtocolHash(ProtocolOf(other_mass)) != base);

  nlohmann::json g = c;
  g["plant"] = "gtx3";
  const std::string gtx3 = ProtocolHash(ProtocolOf(g));
  nlohmann::json g2 = g;
  g2["robot"]["multibody"]["servo"]["kp"] = 100.0;
  CHECK(ProtocolHash(ProtocolOf(g2)) != gtx3);
  nlohmann::json g3 = g;
  g3["lipm"]["rtol"] = 1e-6;
  CHECK(ProtocolHash(ProtocolOf(g3)) == gtx3);
}
