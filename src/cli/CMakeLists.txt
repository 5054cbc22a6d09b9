# The gaitproof command line. MPI is optional: with it, `mpirun -np R gaitproof run ...` splits
# a campaign over R ranks; without it, such a launch is refused (use --shard K/N instead).
if(NOT TARGET gaitproof_engine)
  return()
endif()
# The option layer every command shares (options.h): a library of its own, so that the option
# fuzz target and the report commands' library use the same checks.
add_library(gaitproof_cli_options STATIC options.cc)
target_include_directories(gaitproof_cli_options PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_cli_options PUBLIC gaitproof_core CLI11::CLI11 PRIVATE gaitproof_warnings)
# Every command (commands.h) as a library: the executable is its main, and the option fuzz
# target (fuzz/fuzz_options.cc) parses argument vectors with the same commands.
add_library(gaitproof_cli STATIC main.cc process.cc stl_command.cc)
target_include_directories(gaitproof_cli PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_cli PUBLIC gaitproof_cli_options gaitproof_engine gaitproof_stl CLI11::CLI11
                      PRIVATE gaitproof_warnings)
add_executable(gaitproof gaitproof_main.cc)
target_link_libraries(gaitproof PRIVATE gaitproof_cli gaitproof_warnings)
if(TARGET gaitproof_analysis AND TARGET gaitproof_report)
  target_sources(gaitproof_cli PRIVATE analysis_commands.cc)
  target_link_libraries(gaitproof_cli PUBLIC gaitproof_analysis)
  target_compile_definitions(gaitproof_cli PRIVATE GAITPROOF_HAVE_ANALYSIS=1)
endif()
if(TARGET gaitproof_report)
  # The report subcommands (report_commands.h): a library of their own, so that tests/cli drives
  # them in-process too.
  add_library(gaitproof_cli_report STATIC report_commands.cc)
  target_include_directories(gaitproof_cli_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(gaitproof_cli_report PUBLIC gaitproof_report gaitproof_cli_options CLI11::CLI11 PRIVATE gaitproof_warnings)
  target_link_libraries(gaitproof_cli PUBLIC gaitproof_cli_report)
  target_sources(gaitproof_cli PRIVATE replay_html.cc)
  target_compile_definitions(gaitproof_cli PRIVATE GAITPROOF_HAVE_REPORT=1)
endif()
option(GAITPROOF_WITH_MPI "Build MPI support into the command line when MPI is found" ON)
if(GAITPROOF_WITH_MPI AND TARGET MPI::MPI_CXX)
  target_link_libraries(gaitproof_cli PUBLIC MPI::MPI_CXX)
  if(TARGET gaitproof_analysis AND TARGET gaitproof_report)
    target_sources(gaitproof_cli PRIVATE mpi_batches.cc)
  endif()
  target_compile_definitions(gaitproof_cli PRIVATE GAITPROOF_HAVE_MPI=1
    GAITPROOF_MPI_VERSION="MPI standard ${MPI_CXX_VERSION}")
  message(STATUS "gaitproof: MPI support on (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "gaitproof: MPI support off")
endif()
