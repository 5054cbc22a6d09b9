# gaitproof_monitors: one file per monitor behind the one Monitor interface. A monitor is its
# file: its GAITPROOF_REGISTER_MONITOR(Class, "kind", "signal", "unit") line registers it and names
# its margin as a formula signal (monitors/registry.h).
#
# The registrations are called from a list generated from those lines at build time, not run
# by static registrar objects: this is a static library, and a linker drops an archive member
# nothing references, so a self-registering monitor would silently vanish from the registry
# (or need --whole-archive on every link line). The generated list references each one.
file(GLOB GP_MONITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_MONITOR_SOURCES)
  return()
endif()
set(GP_MONITOR_SOURCES_FILE ${CMAKE_CURRENT_BINARY_DIR}/monitor_sources.txt)
string(REPLACE ";" "\n" GP_MONITOR_SOURCES_LINES "${GP_MONITOR_SOURCES}")
file(CONFIGURE OUTPUT ${GP_MONITOR_SOURCES_FILE} CONTENT "${GP_MONITOR_SOURCES_LINES}\n")
set(GP_MONITOR_LIST ${CMAKE_BINARY_DIR}/generated/monitor_registrations.cc)
# The list is rewritten only when it changes (no recompilation for an unrelated edit); the stamp
# records that it is up to date.
set(GP_MONITOR_STAMP ${CMAKE_CURRENT_BINARY_DIR}/monitor_registrations.stamp)
add_custom_command(OUTPUT ${GP_MONITOR_STAMP} BYPRODUCTS ${GP_MONITOR_LIST}
  COMMAND ${CMAKE_COMMAND} -DSOURCES_FILE=${GP_MONITOR_SOURCES_FILE} -DOUT=${GP_MONITOR_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/monitor_registrations.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${GP_MONITOR_STAMP}
  DEPENDS ${GP_MONITOR_SOURCES} ${GP_MONITOR_SOURCES_FILE} ${PROJECT_SOURCE_DIR}/cmake/monitor_registrations.cmake
  COMMENT "monitor registrations" VERBATIM)
add_library(gaitproof_monitors STATIC ${GP_MONITOR_SOURCES} ${GP_MONITOR_LIST} ${GP_MONITOR_STAMP})
target_include_directories(gaitproof_monitors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitproof_monitors PUBLIC gaitproof_core gaitproof_stl PRIVATE gaitproof_warnings)
