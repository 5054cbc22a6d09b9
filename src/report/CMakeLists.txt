# gaitproof_report: certification and comparison (on gaitproof_stats), the campaign summary, the
# HTML, Markdown, JSON and JUnit reports, what the `report`, `certify`, `compare`, `diff` and
# `history` commands do (src/cli registers them). Reads the results store; never runs a
# simulation (a replayed trace comes in through a hook).
file(GLOB GP_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_REPORT_SOURCES)
  return()
endif()
add_library(gaitproof_report STATIC ${GP_REPORT_SOURCES})
if(TARGET Boost::headers)
  set(GP_BOOST_HEADERS Boost::headers)
else()
  set(GP_BOOST_HEADERS Boost::boost)
endif()
# gaitproof_plant_sections: the table of which config sections belong to which plant (the
# protocol of a run, analysis.h ProtocolOf); the report links no plant and runs none.
target_link_libraries(gaitproof_report PUBLIC gaitproof_store gaitproof_stats
  nlohmann_json::nlohmann_json ${GP_BOOST_HEADERS} PRIVATE gaitproof_plant_sections gaitproof_warnings)
# The replay page's bundled script (cmake/replay_assets.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/replay_assets.cmake)
target_link_libraries(gaitproof_report PRIVATE gaitproof_replay_assets)
