# gaitproof_api: the public C++ entry point (include/gaitproof/gaitproof.h): load a campaign,
# run chosen scenarios, read verdicts, keep them in a results database.
if(NOT TARGET gaitproof_engine)
  return()
endif()
add_library(gaitproof_api STATIC gaitproof.cc)
target_include_directories(gaitproof_api PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(gaitproof_api PUBLIC gaitproof_engine PRIVATE gaitproof_warnings)
