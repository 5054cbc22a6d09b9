# plants/gtx3: the GTX-III as built, in Simbody 3.7 (model from gtx3.urdf via urdfdom), with its
# robot-side software (pattern generator, leg IK, estimator) behind the Plant interface.
#
# Three libraries:
#   gaitproof_plant_gtx3_spec          its robot spec section `multibody:` (core only; always built)
#   gaitproof_plant_gtx3               the plant (needs Simbody and urdfdom)
#   gaitproof_plant_gtx3_registration  its registry entry (plants/CMakeLists.txt): name, section,
#                                      provenance; the factory only when the plant is built
option(GAITPROOF_WITH_GTX3 "Build the Simbody GTX-III plant" ON)

add_library(gaitproof_plant_gtx3_spec STATIC ${CMAKE_CURRENT_SOURCE_DIR}/multibody_spec.cc)
target_include_directories(gaitproof_plant_gtx3_spec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitproof_plant_gtx3_spec PUBLIC gaitproof_core PRIVATE gaitproof_warnings)

file(GLOB GP_GTX3_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GP_GTX3_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/multibody_spec.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/registration.cc)
if(GAITPROOF_WITH_GTX3 AND GP_GTX3_SOURCES)
  if(NOT TARGET SimTKsimbody)
    message(FATAL_ERROR "gtx3 plant: Simbody target SimTKsimbody not found (install libsimbody-dev)")
  endif()
  if(NOT TARGET urdfdom::urdfdom_model)
    message(FATAL_ERROR "gtx3 plant: urdfdom::urdfdom_model not found (install liburdfdom-dev)")
  endif()
  add_library(gaitproof_plant_gtx3 STATIC ${GP_GTX3_SOURCES})
  target_include_directories(gaitproof_plant_gtx3 PUBLIC ${PROJECT_SOURCE_DIR})
  # Simbody's and urdfdom's headers are third-party: include them as SYSTEM so that our warning
  # flags apply to our code only.
  get_target_property(GP_SIMBODY_INC SimTKsimbody INTERFACE_INCLUDE_DIRECTORIES)
  if(GP_SIMBODY_INC)
    target_include_directories(gaitproof_plant_gtx3 SYSTEM PRIVATE ${GP_SIMBODY_INC})
  endif()
  target_link_libraries(gaitproof_plant_gtx3 PUBLIC gaitproof_plant_gtx3_spec gaitproof_core SimTKsimbody
    urdfdom::urdfdom_model PRIVATE gaitproof_warnings)

  # Exploratory trace driver (plants/gtx3/tools/README.md); not part of the tests.
  if(TARGET gaitproof_control)
    add_executable(gtx3_trace ${CMAKE_CURRENT_SOURCE_DIR}/tools/gtx3_trace.cc)
    target_compile_definitions(gtx3_trace PRIVATE GAITPROOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(gtx3_trace PRIVATE gaitproof_plant_gtx3 gaitproof_control gaitproof_warnings)
  endif()
endif()

add_library(gaitproof_plant_gtx3_registration STATIC ${CMAKE_CURRENT_SOURCE_DIR}/registration.cc)
target_link_libraries(gaitproof_plant_gtx3_registration PUBLIC gaitproof_plant_gtx3_spec
  PRIVATE gaitproof_warnings)
if(TARGET gaitproof_plant_gtx3)
  target_link_libraries(gaitproof_plant_gtx3_registration PUBLIC gaitproof_plant_gtx3)
  target_compile_definitions(gaitproof_plant_gtx3_registration PRIVATE GAITPROOF_GTX3_BUILT=1
    GAITPROOF_SIMBODY_VERSION="$<IF:$<BOOL:${Simbody_FOUND}>,${Simbody_VERSION},not found>"
    GAITPROOF_URDFDOM_VERSION="$<IF:$<BOOL:${urdfdom_FOUND}>,${urdfdom_VERSION},not found>")
endif()
gaitproof_register_plant(RegisterGtx3Plant gaitproof_plant_gtx3_registration NAME gtx3 ROBOT_SECTION multibody)
