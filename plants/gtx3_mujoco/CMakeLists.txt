# plants/gtx3_mujoco: the GTX-III plant's robot software (plants/gtx3) over MuJoCo's dynamics
# and contact (docs/plants.md §3). MuJoCo 2.2.2 is Debian's libmujoco-dev (its CMake package
# also needs libqhull-dev); scripts/setup.sh installs both. Without MuJoCo (or with
# -DGAITPROOF_WITH_MUJOCO=OFF) the name `gtx3_mujoco` stays registered and making the plant is
# an error naming the missing library; everything else builds and tests as before.
#
# Two libraries:
#   gaitproof_plant_gtx3_mujoco               the plant (needs MuJoCo and gaitproof_plant_gtx3)
#   gaitproof_plant_gtx3_mujoco_registration  its registry entry; the factory only when built
# and the target gaitproof_mujoco (MuJoCo's C API) for the benchmark's MuJoCo peer.
option(GAITPROOF_WITH_MUJOCO "Build the MuJoCo GTX-III plant (and bench_gtx3's MuJoCo peer) when MuJoCo is found" ON)

set(GP_MUJOCO_TARGET "")
if(GAITPROOF_WITH_MUJOCO AND NOT CMAKE_DISABLE_FIND_PACKAGE_mujoco AND TARGET gaitproof_plant_gtx3)
  find_package(mujoco CONFIG QUIET)
  if(TARGET mujoco::mujoco)
    # Debian's 2.2.2 package exports /usr/include/libqhull_r/ as an include directory (from
    # libqhull-dev): a missing directory would stop the build at generation, so check first.
    get_target_property(GP_MUJOCO_INC mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    set(GP_MUJOCO_CONFIG_OK TRUE)
    foreach(dir ${GP_MUJOCO_INC})
      if(NOT EXISTS "${dir}")
        set(GP_MUJOCO_CONFIG_OK FALSE)
        message(STATUS "MuJoCo CMake package names a missing directory ${dir} (install libqhull-dev); "
                       "looking for the header and library directly")
      endif()
    endforeach()
    if(GP_MUJOCO_CONFIG_OK)
      set(GP_MUJOCO_TARGET mujoco::mujoco)
      set(GP_MUJOCO_HOW "CMake package, version ${mujoco_VERSION}")
    endif()
  endif()
  if(NOT GP_MUJOCO_TARGET)
    # No usable CMake package: the header and the library are enough (the C API only).
    find_path(GP_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
    find_library(GP_MUJOCO_LIBRARY mujoco)
    if(GP_MUJOCO_INCLUDE_DIR AND GP_MUJOCO_LIBRARY)
      add_library(gaitproof_mujoco_c INTERFACE IMPORTED GLOBAL)
      set_target_properties(gaitproof_mujoco_c PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${GP_MUJOCO_INCLUDE_DIR}"
                            INTERFACE_LINK_LIBRARIES "${GP_MUJOCO_LIBRARY}")
      set(GP_MUJOCO_TARGET gaitproof_mujoco_c)
      set(GP_MUJOCO_HOW "${GP_MUJOCO_LIBRARY}")
    endif()
  endif()
endif()

if(GP_MUJOCO_TARGET)
  message(STATUS "MuJoCo found (${GP_MUJOCO_HOW}): building plant gtx3_mujoco")
  add_library(gaitproof_plant_gtx3_mujoco STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_physics.cc)
  target_include_directories(gaitproof_plant_gtx3_mujoco PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(gaitproof_plant_gtx3_mujoco PUBLIC gaitproof_plant_gtx3 ${GP_MUJOCO_TARGET}
    PRIVATE gaitproof_warnings)
else()
  message(STATUS "MuJoCo not used: plant gtx3_mujoco is not built (its name stays registered; "
                 "install libmujoco-dev libqhull-dev, see scripts/setup.sh)")
endif()

add_library(gaitproof_plant_gtx3_mujoco_registration STATIC ${CMAKE_CURRENT_SOURCE_DIR}/registration.cc)
target_link_libraries(gaitproof_plant_gtx3_mujoco_registration PUBLIC gaitproof_plant_gtx3_spec
  PRIVATE gaitproof_warnings)
if(TARGET gaitproof_plant_gtx3_mujoco)
  target_link_libraries(gaitproof_plant_gtx3_mujoco_registration PUBLIC gaitproof_plant_gtx3_mujoco)
  target_compile_definitions(gaitproof_plant_gtx3_mujoco_registration PRIVATE GAITPROOF_GTX3_MUJOCO_BUILT=1)
endif()
gaitproof_register_plant(RegisterGtx3MujocoPlant gaitproof_plant_gtx3_mujoco_registration NAME gtx3_mujoco
  ROBOT_SECTION multibody)
