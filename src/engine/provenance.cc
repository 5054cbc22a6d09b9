#include "engine/provenance.h"

#include "gaitproof_version.h"  // GAITPROOF_GIT_DESCRIBE, generated at build time

#include <ctime>

#include <Eigen/Core>
#include <boost/version.hpp>
#include <sqlite3.h>
#include <sundials/sundials_config.h>
#include <yaml-cpp/yaml.h>

#include "engine/plants.h"
#include "plants/registry.h"

#ifndef GAITPROOF_GIT_DESCRIBE
#define GAITPROOF_GIT_DESCRIBE "unknown"
#endif
#ifndef GAITPROOF_CXX_FLAGS
#define GAITPROOF_CXX_FLAGS ""
#endif

namespace gaitproof {

std::string CodeVersion() { return GAITPROOF_GIT_DESCRIBE; }

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

nlohmann::json BuildProvenance() {
  nlohmann::json p;
  p["code_version"] = GAITPROOF_GIT_DESCRIBE;
  p["compiler"] = std::string(GAITPROOF_COMPILER) + " (" + __VERSION__ + ")";
  p["build_type"] = GAITPROOF_BUILD_TYPE;
  p["cxx_flags"] = GAITPROOF_CXX_FLAGS;
  p["cxx_standard"] = static_cast<std::int64_t>(__cplusplus);
  p["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
               "." + std::to_string(EIGEN_MINOR_VERSION);
  p["sundials"] = SUNDIALS_VERSION;
  p["yaml_cpp"] = GAITPROOF_YAML_CPP_VERSION;
  p["sqlite"] = {{"runtime", sqlite3_libversion()}, {"headers", SQLITE_VERSION}, {"source_id", sqlite3_sourceid()}};
  p["boost"] = BOOST_LIB_VERSION;
  p["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                       std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                       std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  for (const auto& plant : BuiltinPlants().entries())  // each plant's libraries
    if (plant.provenance) plant.provenance(p);
  p["plants"] = PlantNames();
  p["random_generator"] = "Random123 Philox4x64-10, key (seed, episode), counter (n, purpose hash)";
  return p;
}

}  // namespace gaitproof
