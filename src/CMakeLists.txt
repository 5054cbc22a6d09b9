# src/: the core, the formula language, the controller, the results store, statistics, reports,
# the episode and campaign engine, the command line. Arrows point one way: stl, control, store
# and stats depend on core; report reads the store (and asks the plant section table which config sections
# are whose); engine drives plants and monitors through their interfaces and registries and
# writes the store; the command line ties them together. Plants (plants/) depend on core only,
# monitors (monitors/) on core and stl; both register themselves from their own folders.
add_subdirectory(core)
add_subdirectory(stl)
add_subdirectory(control)
add_subdirectory(store)
add_subdirectory(stats)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()
# engine and cli are added from the top level, after plants/ and monitors/.
