# Example programs that use the public API (include/gaitproof/gaitproof.h). Each is run by the
# test suite (tests/CMakeLists.txt), so an example that stops working fails the tests.
if(NOT TARGET gaitproof_api)
  return()
endif()
add_executable(push_probe push_probe.cc)
target_link_libraries(push_probe PRIVATE gaitproof_api gaitproof_warnings)
