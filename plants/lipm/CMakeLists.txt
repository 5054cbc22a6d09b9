# gaitproof_plant_lipm: the exact LIPM, integrated with SUNDIALS CVODE (or ARKODE ERK; closed
# form as oracle). SUNDIALS::arkode_shared is imported by the SUNDIALS package config even though
# the top level only asks for the cvode component.
file(GLOB GP_LIPM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_LIPM_SOURCES)
  return()
endif()
add_library(gaitproof_plant_lipm STATIC ${GP_LIPM_SOURCES})
target_include_directories(gaitproof_plant_lipm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitproof_plant_lipm PUBLIC gaitproof_core
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode_shared SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  gaitproof_warnings)
