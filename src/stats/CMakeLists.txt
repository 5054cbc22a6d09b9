# gaitproof_stats: the statistics of certification, comparison and estimation
# (docs/monitors.md §5): Clopper-Pearson bounds and intervals, Fisher's, McNemar's and
# Wilcoxon's tests, Holm's adjustment, on Boost.Math. Depends on core only (its errors); the
# report and the analyses use it.
add_library(gaitproof_stats STATIC ${CMAKE_CURRENT_SOURCE_DIR}/stats.cc ${CMAKE_CURRENT_SOURCE_DIR}/sequential.cc)
if(TARGET Boost::headers)
  set(GP_STATS_BOOST Boost::headers)
else()
  set(GP_STATS_BOOST Boost::boost)
endif()
target_include_directories(gaitproof_stats PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitproof_stats PUBLIC gaitproof_core PRIVATE ${GP_STATS_BOOST} gaitproof_warnings)

# The error rates of the sequential decision under optional stopping, against repeated fixed-n
# Clopper-Pearson looks (docs/monitors.md §5.4): a study, not part of the tests.
add_executable(sequential_study ${CMAKE_CURRENT_SOURCE_DIR}/tools/sequential_study.cc)
target_link_libraries(sequential_study PRIVATE gaitproof_stats gaitproof_warnings)
