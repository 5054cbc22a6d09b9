# The Python module's tests (pytest, docs/python.md §6): one ctest entry per test file, run by
# Debian's interpreter against the package in the build tree (build/python).
if(NOT GAITPROOF_HAVE_PYTHON OR NOT TARGET gaitproof)
  message(STATUS "Python tests: NOT registered (the Python module is not built)")
  return()
endif()
execute_process(COMMAND ${GAITPROOF_PYTHON_EXECUTABLE} -c "import pytest, pandas, numpy"
                RESULT_VARIABLE GAITPROOF_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
if(GAITPROOF_PYTEST_MISSING)
  message(STATUS "Python tests: NOT registered (${GAITPROOF_PYTHON_EXECUTABLE} lacks pytest, pandas or numpy; scripts/setup.sh installs them)")
  return()
endif()
file(GLOB GAITPROOF_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${GAITPROOF_PYTESTS})
  get_filename_component(stem ${file} NAME_WE)
  set(name "python: ${stem}")
  add_test(NAME "${name}"
           COMMAND ${GAITPROOF_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("${name}" PROPERTIES LABELS "python" TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GAITPROOF_EXE=$<TARGET_FILE:gaitproof>;GAITPROOF_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
