# Google Benchmark programs: speed targets are measured here, never asserted in tests.
find_package(benchmark 1.7 QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks are not built")
  return()
endif()
if(NOT TARGET gaitproof_engine)
  return()
endif()
file(GLOB GP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${GP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "bench_gtx3" AND NOT TARGET gaitproof_plant_gtx3)
    continue()
  endif()
  if(name STREQUAL "bench_history" AND NOT TARGET gaitproof_report)
    continue()
  endif()
  add_executable(${name} ${src})
  if(name STREQUAL "bench_history")
    target_link_libraries(${name} PRIVATE gaitproof_report)
  endif()
  # Only through the engine, which orders the LIPM plant's static SUNDIALS ahead of Simbody's
  # libraries (plants/lipm/CMakeLists.txt explains why the order matters).
  target_link_libraries(${name} PRIVATE benchmark::benchmark gaitproof_engine gaitproof_warnings)
  target_compile_definitions(${name} PRIVATE GAITPROOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# With the MuJoCo plant built (plants/gtx3_mujoco/CMakeLists.txt finds MuJoCo), bench_gtx3 also
# runs it in closed loop and the MuJoCo peer replaying the plant's joint targets (bench_gtx3.cc).
set(GP_MUJOCO_TARGET "")
if(TARGET bench_gtx3 AND TARGET gaitproof_plant_gtx3_mujoco)
  set(GP_MUJOCO_TARGET gaitproof_plant_gtx3_mujoco)
  message(STATUS "bench_gtx3 includes the MuJoCo plant and peer")
  target_link_libraries(bench_gtx3 PRIVATE gaitproof_plant_gtx3_mujoco)
  target_compile_definitions(bench_gtx3 PRIVATE GAITPROOF_HAVE_MUJOCO=1)
elseif(TARGET bench_gtx3)
  message(STATUS "MuJoCo not used: bench_gtx3 is built without the MuJoCo plant and peer")
endif()

# The benchmarks start and run: one short iteration each of the CVODE paper episode and of the
# LIPM plant, so a broken benchmark build or link is caught by the test suite (timings are not
# judged here).
if(TARGET bench_campaign)
  add_test(NAME "bench: bench_campaign runs a CVODE paper episode"
           COMMAND bench_campaign --benchmark_filter=BM_PaperEpisode/0 --benchmark_min_time=0.01)
  set_tests_properties("bench: bench_campaign runs a CVODE paper episode" PROPERTIES LABELS "bench")
endif()
if(TARGET bench_lipm)
  add_test(NAME "bench: bench_lipm runs"
           COMMAND bench_lipm --benchmark_filter=BM_LipmWalkingLoop --benchmark_min_time=0.01)
  set_tests_properties("bench: bench_lipm runs" PROPERTIES LABELS "bench")
endif()
if(TARGET bench_stl)
  add_test(NAME "bench: bench_stl runs"
           COMMAND bench_stl --benchmark_filter=BM_OnlineSample/4 --benchmark_min_time=0.01)
  set_tests_properties("bench: bench_stl runs" PROPERTIES LABELS "bench")
endif()
# The MuJoCo peer starts and runs (one recorded plant episode, then three 20 s MuJoCo runs of
# the standing variant; a few seconds).
if(GP_MUJOCO_TARGET)
  add_test(NAME "bench: bench_gtx3 runs the MuJoCo peer"
           COMMAND bench_gtx3 --benchmark_filter=mujoco_standing_push)
  set_tests_properties("bench: bench_gtx3 runs the MuJoCo peer" PROPERTIES LABELS "bench")
endif()
