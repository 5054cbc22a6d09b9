# The Python module `gaitproof` (docs/python.md): python/module.cc and python/database.cc bind
# the public C++ API with pybind11 into gaitproof/_gaitproof*.so; python/gaitproof/*.py wraps it
# in data frames. Built against Debian's interpreter (/usr/bin/python3 unless
# GAITPROOF_PYTHON_EXECUTABLE names another), the one scripts/setup.sh installs numpy, pandas
# and pytest for. Importable from the build tree with PYTHONPATH=build/python; `cmake --install`
# puts the package in GAITPROOF_PYTHON_INSTALL_DIR (under the install prefix).
if(NOT TARGET gaitproof_api)
  return()
endif()
set(GAITPROOF_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built and tested for")
set(Python3_EXECUTABLE ${GAITPROOF_PYTHON_EXECUTABLE})
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module: NOT built (needs pybind11-dev and python3-dev for ${GAITPROOF_PYTHON_EXECUTABLE}; scripts/setup.sh installs them); everything else builds and tests without it")
  return()
endif()
message(STATUS "Python module: built for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# The module links the project's static libraries into a shared object: those it links are
# compiled position-independent, without semantic interposition (nothing of ours is meant to
# be replaced at load time, so calls inside a library stay inlinable). Executables are not
# affected.
function(gaitproof_position_independent target)
  get_target_property(type ${target} TYPE)
  get_target_property(imported ${target} IMPORTED)
  get_target_property(done ${target} GAITPROOF_PIC_DONE)
  if(imported OR done)
    return()
  endif()
  set_target_properties(${target} PROPERTIES GAITPROOF_PIC_DONE ON)
  set(properties INTERFACE_LINK_LIBRARIES)
  if(type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "OBJECT_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition>)
    set(properties LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
  elseif(NOT type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  foreach(property ${properties})
    get_target_property(deps ${target} ${property})
    if(deps)
      foreach(dep ${deps})
        if(TARGET ${dep})
          gaitproof_position_independent(${dep})
        endif()
      endforeach()
    endif()
  endforeach()
endfunction()
define_property(TARGET PROPERTY GAITPROOF_PIC_DONE BRIEF_DOCS "compiled for the Python module" FULL_DOCS "python/CMakeLists.txt")
gaitproof_position_independent(gaitproof_api)

set(GAITPROOF_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/gaitproof)
pybind11_add_module(gaitproof_python MODULE module.cc database.cc)
set_target_properties(gaitproof_python PROPERTIES OUTPUT_NAME _gaitproof LIBRARY_OUTPUT_DIRECTORY ${GAITPROOF_PYTHON_DIR})
target_link_libraries(gaitproof_python PRIVATE gaitproof_api gaitproof_warnings)
# Only the module's entry point is exported: the project's symbols stay inside it.
set(GAITPROOF_PYTHON_EXPORTS ${CMAKE_CURRENT_BINARY_DIR}/exports.map)
file(WRITE ${GAITPROOF_PYTHON_EXPORTS} "{ global: PyInit__gaitproof; local: *; };\n")
target_link_options(gaitproof_python PRIVATE -Wl,--version-script=${GAITPROOF_PYTHON_EXPORTS})

# The package's Python files beside the compiled module, copied at every build.
file(GLOB GAITPROOF_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gaitproof/*.py)
add_custom_command(TARGET gaitproof_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${GAITPROOF_PYTHON_SOURCES} ${GAITPROOF_PYTHON_DIR}/
  COMMENT "gaitproof Python package in ${GAITPROOF_PYTHON_DIR}")

set(GAITPROOF_PYTHON_INSTALL_DIR lib/python3.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where `cmake --install` puts the package gaitproof, relative to the install prefix")
install(TARGETS gaitproof_python LIBRARY DESTINATION ${GAITPROOF_PYTHON_INSTALL_DIR}/gaitproof)
install(FILES ${GAITPROOF_PYTHON_SOURCES} DESTINATION ${GAITPROOF_PYTHON_INSTALL_DIR}/gaitproof)
set(GAITPROOF_HAVE_PYTHON ON PARENT_SCOPE)
