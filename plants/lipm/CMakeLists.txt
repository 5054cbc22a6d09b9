# gaitproof_plant_lipm: the exact LIPM, integrated with SUNDIALS CVODE (or ARKODE ERK; closed
# form as oracle).
#
# SUNDIALS is linked statically and its symbols are kept out of the executables' dynamic symbol
# tables (--exclude-libs, naming their archives): Simbody's SimTKmath bundles an old CPODES with its own N_Vector,
# dense-matrix and Gram-Schmidt functions under the very same names (about 100 symbols), and
# with the shared SUNDIALS libraries loaded the dynamic linker binds SimTKmath's calls to
# SUNDIALS' versions, which crashes the multibody plant's integrator. The static archives
# (SUNDIALS::*_static, imported by the SUNDIALS package config) keep the two apart.
file(GLOB GP_LIPM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT GP_LIPM_SOURCES)
  return()
endif()
add_library(gaitproof_plant_lipm STATIC ${GP_LIPM_SOURCES})
target_include_directories(gaitproof_plant_lipm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitproof_plant_lipm PUBLIC gaitproof_core
  PRIVATE SUNDIALS::cvode_static SUNDIALS::arkode_static SUNDIALS::nvecserial_static
  SUNDIALS::sunmatrixdense_static SUNDIALS::sunlinsoldense_static SUNDIALS::sunnonlinsolfixedpoint_static
  SUNDIALS::sunnonlinsolnewton_static SUNDIALS::generic_static
  gaitproof_warnings)
# Only SUNDIALS' archives: `ALL` would also hide a sanitizer's static runtime (clang links
# ASan's as an archive), whose malloc and operator new the shared libraries must bind to.
target_link_options(gaitproof_plant_lipm INTERFACE
  "LINKER:--exclude-libs,libsundials_cvode.a:libsundials_arkode.a:libsundials_nvecserial.a:libsundials_sunmatrixdense.a:libsundials_sunlinsoldense.a:libsundials_sunnonlinsolfixedpoint.a:libsundials_sunnonlinsolnewton.a:libsundials_generic.a")
gaitproof_register_plant(RegisterLipmPlant gaitproof_plant_lipm NAME lipm OPTIONS_SECTION lipm)
