# gaitproof_monitors: one file per monitor behind the one Monitor interface.
file(GLOB GP_MONITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_MONITOR_SOURCES)
  return()
endif()
add_library(gaitproof_monitors STATIC ${GP_MONITOR_SOURCES})
target_include_directories(gaitproof_monitors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitproof_monitors PUBLIC gaitproof_core PRIVATE gaitproof_warnings)
