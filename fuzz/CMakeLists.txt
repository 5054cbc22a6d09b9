# Fuzz targets (fuzz/README.md): one per loader of user input. Each defines
# LLVMFuzzerTestOneInput. With GAITPROOF_FUZZ=ON (clang; scripts/sanitize.sh builds it so) they
# link libFuzzer and the suite fuzzes each for a few seconds from the committed corpus; in any
# other build they link corpus_driver.cc and the suite runs each over the corpus once.
set(GP_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
# libFuzzer flags of a target's fixed-seed run: the formula parser gets the language's words
# (formula.dict) and inputs as long as a formula may be (docs/fuzzing.md §4).
set(GP_FUZZ_FLAGS_formula -dict=${CMAKE_CURRENT_SOURCE_DIR}/formula.dict -max_len=131072 -len_control=0)

function(gaitproof_fuzz_target name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} gaitproof_warnings)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE GAITPROOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(GAITPROOF_FUZZ)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME "fuzz: ${name} replays its corpus"
             COMMAND fuzz_${name} -runs=0 ${GP_FUZZ_CORPUS}/${name})
    # A fixed seed and count: the same 5000 inputs on every run of the suite (at most 60 s).
    add_test(NAME "fuzz: ${name}, 5000 inputs from its corpus (seed 1) without a finding"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_for.sh $<TARGET_FILE:fuzz_${name}>
                     ${GP_FUZZ_CORPUS}/${name} 60 5000 1 ${GP_FUZZ_FLAGS_${name}})
    set_tests_properties("fuzz: ${name} replays its corpus" "fuzz: ${name}, 5000 inputs from its corpus (seed 1) without a finding"
                         PROPERTIES LABELS "fuzz" TIMEOUT 120)
  else()
    target_sources(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/corpus_driver.cc)
    add_test(NAME "fuzz: ${name} replays its corpus" COMMAND fuzz_${name} ${GP_FUZZ_CORPUS}/${name})
    set_tests_properties("fuzz: ${name} replays its corpus" PROPERTIES LABELS "fuzz" TIMEOUT 120)
  endif()
endfunction()

if(TARGET gaitproof_engine)
  gaitproof_fuzz_target(campaign gaitproof_engine)
  gaitproof_fuzz_target(robot_spec gaitproof_engine)
endif()
gaitproof_fuzz_target(requirements gaitproof_core)
if(TARGET gaitproof_plant_gtx3)
  gaitproof_fuzz_target(urdf gaitproof_plant_gtx3)
endif()
if(TARGET gaitproof_report)
  gaitproof_fuzz_target(baseline gaitproof_report)
endif()
gaitproof_fuzz_target(results_db gaitproof_store)
gaitproof_fuzz_target(formula gaitproof_stl)
if(TARGET gaitproof_cli)
  gaitproof_fuzz_target(options gaitproof_cli)
endif()

