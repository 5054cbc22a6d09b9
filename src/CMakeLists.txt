# src/: the core, the controller, the episode and campaign engine, the command line.
add_subdirectory(core)
add_subdirectory(control)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()
add_subdirectory(engine)
add_subdirectory(cli)
