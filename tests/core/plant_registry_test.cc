// core/plant_registry.h: registrations are checked against the table of sections that the
// plants' CMake calls declare (cmake/plants.cmake).
#include <catch2/catch.hpp>

#include "core/error.h"
#include "core/plant_registry.h"

using namespace gaitproof;

TEST_CASE("Registrations naming the sections of their CMake call pass the check, and any difference fails it") {
  PlantRegistry registry;
  PlantRegistration a;
  a.name = "alpha";
  a.options_key = "alpha";
  registry.Add(a);
  PlantRegistration b;
  b.name = "beta";
  b.robot_section = "body";
  registry.Add(b);
  CHECK_NOTHROW(CheckPlantSections(registry, {{"alpha", "alpha", ""}, {"beta", "", "body"}}));
  CHECK_THROWS_AS(CheckPlantSections(registry, {{"alpha", "", ""}}), RuntimeFailure);
  CHECK_THROWS_WITH(CheckPlantSections(registry, {{"beta", "", "other"}}), Catch::Contains("'beta'"));
  CHECK_THROWS_WITH(CheckPlantSections(registry, {{"gamma", "", ""}}), Catch::Contains("not registered"));
}
