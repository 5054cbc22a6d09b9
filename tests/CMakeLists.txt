# tests/: Catch2 tests mirroring the source folders, one executable per folder so that each
# folder's tests build and run on their own; tests/bench holds the Google Benchmark programs.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(gaitproof_test_main STATIC test_main.cc)
target_link_libraries(gaitproof_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(gaitproof_test_main PUBLIC GAITPROOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAITPROOF_BINARY_DIR="${PROJECT_BINARY_DIR}")

# gaitproof_add_tests(NAME DIR LIBS...): one test executable from the *.cc files of DIR.
function(gaitproof_add_tests name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE gaitproof_test_main ${ARGN} gaitproof_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # `-w NoTests`: a ctest entry whose filter matches no test case fails instead of passing
  # empty (a test name CMake cannot carry intact, e.g. one with a ';', would otherwise never run).
  catch_discover_tests(${name} TEST_PREFIX "${dir}: " EXTRA_ARGS -w NoTests PROPERTIES LABELS "${dir}")
endfunction()

gaitproof_add_tests(tests_core core gaitproof_core)
gaitproof_add_tests(tests_stl stl gaitproof_stl)
gaitproof_add_tests(tests_stats stats gaitproof_stats)
gaitproof_add_tests(tests_store store gaitproof_store)
if(TARGET gaitproof_control)
  gaitproof_add_tests(tests_control control gaitproof_control)
endif()
if(TARGET gaitproof_plant_lipm AND TARGET gaitproof_control)
  gaitproof_add_tests(tests_plants_lipm plants/lipm gaitproof_plant_lipm gaitproof_control)
endif()
if(TARGET gaitproof_monitors)
  gaitproof_add_tests(tests_monitors monitors gaitproof_monitors)
endif()
if(TARGET gaitproof_engine)
  gaitproof_add_tests(tests_engine engine gaitproof_engine)
endif()
if(TARGET gaitproof_api)
  gaitproof_add_tests(tests_api api gaitproof_api gaitproof_engine)
endif()
add_subdirectory(python)  # pytest over the Python module, when it is built
if(TARGET gaitproof_analysis)
  gaitproof_add_tests(tests_analysis analysis gaitproof_analysis gaitproof_stats)
endif()
if(TARGET push_probe AND TARGET gaitproof)
  add_test(NAME "examples: push_probe runs on the smoke campaign and its episodes replay"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/push_probe_test.sh $<TARGET_FILE:push_probe>
                   $<TARGET_FILE:gaitproof> ${PROJECT_SOURCE_DIR})
  set_tests_properties("examples: push_probe runs on the smoke campaign and its episodes replay"
                       PROPERTIES LABELS "examples" TIMEOUT 300)
endif()
if(TARGET gaitproof)
  # Command-line tests run the real binary (exit codes, files written or not).
  gaitproof_add_tests(tests_cli cli gaitproof_store)
  add_dependencies(tests_cli gaitproof)
  target_compile_definitions(tests_cli PRIVATE GAITPROOF_EXE="$<TARGET_FILE:gaitproof>")
  if(TARGET gaitproof_plant_gtx3)
    target_compile_definitions(tests_cli PRIVATE GAITPROOF_TEST_GTX3=1)
  endif()
  if(TARGET gaitproof_cli_report)
    target_link_libraries(tests_cli PRIVATE gaitproof_cli_report)
    target_compile_definitions(tests_cli PRIVATE GAITPROOF_TEST_REPORT_COMMANDS=1)
  endif()
  # The bad-input trial (docs/fuzzing.md §6): minutes long, so it runs only when asked for,
  # `GAITPROOF_TRIAL=1 ctest -L trial` (skipped otherwise).
  add_test(NAME "trial: over 150 bad invocations of every command exit 2 naming the input and leave nothing"
           COMMAND bash -c "[ -n \"$GAITPROOF_TRIAL\" ] || exit 77; exec bash ${PROJECT_SOURCE_DIR}/scripts/bad-input-trial.sh $<TARGET_FILE:gaitproof>")
  set_tests_properties("trial: over 150 bad invocations of every command exit 2 naming the input and leave nothing"
                       PROPERTIES LABELS "trial" SKIP_RETURN_CODE 77 TIMEOUT 1800)
  add_test(NAME "cli: two runs into one folder, 20 times: exactly one proceeds, the other exits 2"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/concurrent_runs.sh $<TARGET_FILE:gaitproof>
                   ${PROJECT_SOURCE_DIR} 20 5)
  set_tests_properties("cli: two runs into one folder, 20 times: exactly one proceeds, the other exits 2"
                       PROPERTIES LABELS "cli" TIMEOUT 300)
  if(TARGET gaitproof_analysis)
    add_test(NAME "cli: an envelope killed with SIGKILL and resumed equals the uninterrupted envelope"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/search_kill_resume.sh $<TARGET_FILE:gaitproof>
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties("cli: an envelope killed with SIGKILL and resumed equals the uninterrupted envelope"
                         PROPERTIES LABELS "cli" TIMEOUT 300)
  endif()
  if(TARGET gaitproof_report)
    add_test(NAME "cli: smoke run against its committed baseline, report renders in a browser"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/baseline_gate.sh $<TARGET_FILE:gaitproof>
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties("cli: smoke run against its committed baseline, report renders in a browser"
                         PROPERTIES LABELS "cli;report" TIMEOUT 600)
  endif()
  if(TARGET gaitproof_report AND TARGET gaitproof_plant_gtx3)
    add_test(NAME "cli: scripts/nightly.sh at its smallest budget, two nights, the page, JUnit, a regression exits 1"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/nightly_test.sh $<TARGET_FILE:gaitproof>
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties("cli: scripts/nightly.sh at its smallest budget, two nights, the page, JUnit, a regression exits 1"
                         PROPERTIES LABELS "cli;report" TIMEOUT 600)
  endif()
  if(GAITPROOF_WITH_MPI AND TARGET MPI::MPI_CXX)
    add_test(NAME "mpi: mpirun -np 2 gives one database whose export equals the 1-thread export"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpirun_test.sh $<TARGET_FILE:gaitproof>
                     ${PROJECT_SOURCE_DIR} 2)
    set_tests_properties("mpi: mpirun -np 2 gives one database whose export equals the 1-thread export"
                         PROPERTIES LABELS "mpi" TIMEOUT 300 RUN_SERIAL TRUE)
    if(TARGET gaitproof_analysis)
      add_test(NAME "mpi: envelope falsify estimate and certify until decided under mpirun -np 2 write what one process writes"
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpirun_search_test.sh $<TARGET_FILE:gaitproof>
                       ${PROJECT_SOURCE_DIR} 2)
      set_tests_properties("mpi: envelope falsify estimate and certify until decided under mpirun -np 2 write what one process writes"
                           PROPERTIES LABELS "mpi" TIMEOUT 300 RUN_SERIAL TRUE)
    endif()
  endif()
endif()
if(TARGET gaitproof AND TARGET gaitproof_report)
  # The replay pages (docs/replay.md) in headless Chromium with the network off; each test exits
  # 77, shown as skipped with its reason, when node, Chromium or web/node_modules is absent.
  set(gp_replay_modes lipm links bad-input)
  if(TARGET gaitproof_plant_gtx3)
    list(APPEND gp_replay_modes gtx3 diff)
  endif()
  foreach(mode ${gp_replay_modes})
    set(name "browser: replay page ${mode}")
    add_test(NAME "${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_pages.sh
             $<TARGET_FILE:gaitproof> ${PROJECT_SOURCE_DIR} ${mode})
    set_tests_properties("${name}" PROPERTIES LABELS "browser" TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endif()
if(TARGET gaitproof_plant_gtx3)
  gaitproof_add_tests(tests_plants_gtx3 plants/gtx3 gaitproof_plant_gtx3 gaitproof_control)
endif()
if(TARGET gaitproof_plant_gtx3_mujoco)
  gaitproof_add_tests(tests_plants_gtx3_mujoco plants/gtx3_mujoco gaitproof_plant_gtx3_mujoco gaitproof_control)
endif()

if(TARGET gaitproof_report)
  gaitproof_add_tests(tests_report report gaitproof_report)
endif()

if(GAITPROOF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
