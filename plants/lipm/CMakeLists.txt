# gaitproof_plant_lipm: the exact LIPM, integrated with SUNDIALS CVODE (closed form as oracle).
file(GLOB GP_LIPM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_LIPM_SOURCES)
  return()
endif()
add_library(gaitproof_plant_lipm STATIC ${GP_LIPM_SOURCES})
target_include_directories(gaitproof_plant_lipm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitproof_plant_lipm PUBLIC gaitproof_core
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  gaitproof_warnings)
