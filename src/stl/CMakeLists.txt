# gaitproof_stl: the formula language of requirements (docs/requirements.md): its parser, offline
# robustness (stl.h) and online evaluation (stl_online.h, stl_window.h). Depends on core only (its
# errors); monitors, the engine and the command line use it.
add_library(gaitproof_stl STATIC ${CMAKE_CURRENT_SOURCE_DIR}/stl.cc ${CMAKE_CURRENT_SOURCE_DIR}/stl_online.cc)
target_include_directories(gaitproof_stl PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_stl PUBLIC gaitproof_core PRIVATE gaitproof_warnings)
