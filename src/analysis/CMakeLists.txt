# gaitproof_analysis: questions answered by searching chosen scenarios through the public API
# (push-recovery envelopes). Depends on the API and on the monitors' capture-region math.
if(NOT TARGET gaitproof_api)
  return()
endif()
file(GLOB GP_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gaitproof_analysis STATIC ${GP_ANALYSIS_SOURCES})
target_link_libraries(gaitproof_analysis PUBLIC gaitproof_api gaitproof_monitors PRIVATE gaitproof_warnings)
