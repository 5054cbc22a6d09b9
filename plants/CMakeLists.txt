# plants/: one folder per plant behind the one Plant interface.
add_subdirectory(lipm)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gtx3/CMakeLists.txt)
  add_subdirectory(gtx3)
endif()
