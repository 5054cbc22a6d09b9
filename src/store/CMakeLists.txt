# gaitproof_store: the episode result record and the SQLite results store.
file(GLOB GP_STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_STORE_SOURCES)
  return()
endif()
add_library(gaitproof_store STATIC ${GP_STORE_SOURCES})
target_link_libraries(gaitproof_store PUBLIC gaitproof_core SQLite::SQLite3 PRIVATE gaitproof_warnings)
