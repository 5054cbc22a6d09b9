# gaitproof_control: the paper's controller (Eq. 2, the five compensation parameters, S9) and
# the open-loop Section 2 planner. Knows no plant.
file(GLOB GP_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_CONTROL_SOURCES)
  return()
endif()
add_library(gaitproof_control STATIC ${GP_CONTROL_SOURCES})
target_link_libraries(gaitproof_control PUBLIC gaitproof_core PRIVATE gaitproof_warnings)
