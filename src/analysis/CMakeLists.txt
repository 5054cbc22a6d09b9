# gaitproof_analysis: questions answered by searching chosen scenarios through the public API
# (push-recovery envelopes). Depends on the API and on the monitors' capture-region math.
if(NOT TARGET gaitproof_api)
  return()
endif()
file(GLOB GP_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
find_package(pagmo QUIET)
if(NOT TARGET Pagmo::pagmo)
  # Falsification needs CMA-ES from pagmo 2 (Debian libpagmo-dev, installed by scripts/setup.sh).
  list(FILTER GP_ANALYSIS_SOURCES EXCLUDE REGEX "falsify\\.cc$")
  message(STATUS "gaitproof: pagmo not found: falsify is not built")
endif()
add_library(gaitproof_analysis STATIC ${GP_ANALYSIS_SOURCES})
target_link_libraries(gaitproof_analysis PUBLIC gaitproof_api gaitproof_monitors PRIVATE gaitproof_warnings)
if(TARGET Pagmo::pagmo)
  target_link_libraries(gaitproof_analysis PRIVATE Pagmo::pagmo)
  target_compile_definitions(gaitproof_analysis PUBLIC GAITPROOF_HAVE_FALSIFY=1)
endif()
