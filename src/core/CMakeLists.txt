# gaitproof_core: units and frames, the seam types and interfaces, config loading and
# validation, random streams, geometry. Depends on no other gaitproof target.
file(GLOB GP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gaitproof_core STATIC ${GP_CORE_SOURCES})
target_include_directories(gaitproof_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE gaitproof_warnings)
