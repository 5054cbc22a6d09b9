# gaitproof_stats: the statistics of certification, comparison and estimation
# (docs/monitors.md §5): Clopper-Pearson bounds and intervals, Fisher's, McNemar's and
# Wilcoxon's tests, Holm's adjustment, on Boost.Math. Depends on core only (its errors); the
# report and the analyses use it.
add_library(gaitproof_stats STATIC ${CMAKE_CURRENT_SOURCE_DIR}/stats.cc)
if(TARGET Boost::headers)
  set(GP_STATS_BOOST Boost::headers)
else()
  set(GP_STATS_BOOST Boost::boost)
endif()
target_include_directories(gaitproof_stats PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_stats PUBLIC gaitproof_core PRIVATE ${GP_STATS_BOOST} gaitproof_warnings)
