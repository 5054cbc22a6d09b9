# gaitproof_api: the public C++ entry point (include/gaitproof/gaitproof.h): load a campaign,
# run chosen scenarios, read verdicts, keep them in a results database, read databases back,
# replay an episode, check a formula over a trace. The header holds only its own types; the
# engine is a private dependency behind it (convert.cc converts).
if(NOT TARGET gaitproof_engine)
  return()
endif()
add_library(gaitproof_api STATIC gaitproof.cc convert.cc results.cc)
target_include_directories(gaitproof_api PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_api PRIVATE gaitproof_engine gaitproof_warnings)
