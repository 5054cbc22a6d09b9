cmake_minimum_required(VERSION 3.22)
project(gaitproof VERSION 0.1.0 LANGUAGES C CXX)
# C is enabled because SUNDIALS' package config looks for OpenMP::OpenMP_C.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GAITPROOF_WERROR "Treat warnings in gaitproof's own code as errors" ON)
option(GAITPROOF_BUILD_TESTS "Build the Catch2 test suite" ON)
option(GAITPROOF_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GAITPROOF_PYTHON "Build the Python module gaitproof (python/, docs/python.md) when pybind11 is found" ON)
option(GAITPROOF_FUZZ "Link the fuzz targets (fuzz/) with libFuzzer (clang only; scripts/sanitize.sh)" OFF)
if(GAITPROOF_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GAITPROOF_FUZZ=ON needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Simbody 3.7 QUIET)
find_package(urdfdom QUIET)
find_package(MPI COMPONENTS CXX QUIET)
if(NOT TARGET yaml-cpp)
  message(FATAL_ERROR "yaml-cpp target not found")
endif()
if(NOT EXISTS /usr/include/Random123/philox.h)
  message(FATAL_ERROR "Random123 headers not found (install librandom123-dev)")
endif()

# Provenance baked into the binary: the commit, described again at every build (not only at
# configure time), in ${CMAKE_BINARY_DIR}/generated/gaitproof_version.h.
set(GAITPROOF_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/gaitproof_version.h)
add_custom_target(gaitproof_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${GAITPROOF_VERSION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_describe.cmake
  BYPRODUCTS ${GAITPROOF_VERSION_HEADER}
  COMMENT "git describe")

# Warning flags for our own targets only.
add_library(gaitproof_warnings INTERFACE)
target_compile_options(gaitproof_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${GAITPROOF_WERROR}>:-Werror>)

add_subdirectory(src)
add_subdirectory(plants)
add_subdirectory(monitors)
add_subdirectory(src/engine)
add_subdirectory(src/api)
add_subdirectory(src/analysis)
add_subdirectory(src/cli)
add_subdirectory(examples)
if(GAITPROOF_PYTHON)
  add_subdirectory(python)
endif()

if(GAITPROOF_BUILD_TESTS OR GAITPROOF_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
