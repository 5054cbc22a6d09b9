# gaitproof_api: the public C++ entry point (include/gaitproof/gaitproof.h): load a campaign,
# run chosen scenarios, read verdicts, keep them in a results database. The header holds only
# its own types; the engine is a private dependency behind it (gaitproof.cc converts).
if(NOT TARGET gaitproof_engine)
  return()
endif()
add_library(gaitproof_api STATIC gaitproof.cc)
target_include_directories(gaitproof_api PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(gaitproof_api PRIVATE gaitproof_engine gaitproof_warnings)
