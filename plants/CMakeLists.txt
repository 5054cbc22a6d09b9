# plants/: one folder per plant behind the one Plant interface.
add_subdirectory(lipm)
option(GAITPROOF_WITH_GTX3 "Build the Simbody GTX-III plant" ON)
if(GAITPROOF_WITH_GTX3 AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gtx3/CMakeLists.txt)
  add_subdirectory(gtx3)
endif()
