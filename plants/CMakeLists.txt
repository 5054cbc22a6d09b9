# plants/: one folder per plant behind the one Plant interface. A plant is its folder and its
# add_subdirectory line below; the folder's CMakeLists.txt builds its libraries and calls
# gaitproof_register_plant(<function> <library> NAME <name> [OPTIONS_SECTION <key>]
# [ROBOT_SECTION <key>]) for its registration function, which fills a PlantRegistration
# (src/core/plant_registry.h): name, factory, option section, robot spec section, provenance
# entries, capabilities. cmake/plants.cmake generates the call list (gaitproof_plants, linking
# every plant) and the table of sections (gaitproof_plant_sections, linking none).
include(${PROJECT_SOURCE_DIR}/cmake/plants.cmake)

add_subdirectory(lipm)
add_subdirectory(gtx3)
add_subdirectory(gtx3_mujoco)

gaitproof_generate_plant_lists()
