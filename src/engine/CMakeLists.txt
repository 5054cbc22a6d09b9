# gaitproof_engine: campaigns, the plant registry, the episode loop, the runner.
# Knows plants and monitors only through their interfaces and registries (gaitproof_plants
# links every plant of the build).
file(GLOB GP_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT TARGET gaitproof_control OR NOT TARGET gaitproof_plants OR NOT TARGET gaitproof_monitors)
  message(STATUS "engine not built yet: controller, LIPM plant or monitors missing")
  return()
endif()
add_library(gaitproof_engine STATIC ${GP_ENGINE_SOURCES})
# GCC 12 at -O3 reports the value-initialised trigger phase (a std::vector<double>) of the
# FaultSpec the campaign loader reads each fault into as "maybe used uninitialized" once the
# loading of a whole campaign is inlined into Campaign::Visit (the element is `T e{}`,
# src/core/config.h): a false positive, which a #pragma cannot silence across the inlining.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/campaign.cc PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
target_link_libraries(gaitproof_engine PUBLIC gaitproof_core gaitproof_control gaitproof_store
  gaitproof_plants gaitproof_monitors Threads::Threads PRIVATE gaitproof_warnings)
add_dependencies(gaitproof_engine gaitproof_version)
target_include_directories(gaitproof_engine PRIVATE ${CMAKE_BINARY_DIR}/generated)
string(TOUPPER "${CMAKE_BUILD_TYPE}" GP_BUILD_TYPE_UPPER)
target_compile_definitions(gaitproof_engine PRIVATE
  GAITPROOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAITPROOF_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${GP_BUILD_TYPE_UPPER}}"
  GAITPROOF_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  GAITPROOF_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  GAITPROOF_YAML_CPP_VERSION="${yaml-cpp_VERSION}"
  GAITPROOF_BOOST_VERSION="${Boost_VERSION}")
