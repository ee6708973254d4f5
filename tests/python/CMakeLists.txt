# The Python module's tests (pytest, Debian's python3-pytest): one ctest entry per test file, run
# with the interpreter the module is built for and PYTHONPATH at build/python.
if(NOT HYBRIDNAV_PYTHON_DIR)
  return()  # the module is not built (python/CMakeLists.txt says why)
endif()
execute_process(COMMAND ${HYBRIDNAV_PYTHON_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _pytest_missing
                OUTPUT_QUIET ERROR_QUIET)
if(_pytest_missing)
  message(WARNING "python3-pytest or python3-numpy missing for ${HYBRIDNAV_PYTHON_EXECUTABLE}: tests/python skipped")
  return()
endif()
file(GLOB HYBRIDNAV_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${HYBRIDNAV_PYTHON_TESTS})
  get_filename_component(test_name ${test_file} NAME_WE)
  add_test(NAME python.${test_name}
           COMMAND ${HYBRIDNAV_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${test_name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${HYBRIDNAV_PYTHON_DIR};HYBRIDNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};HYBRIDNAV_BINARY=$<TARGET_FILE:hybridnav>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endforeach()
# The threads test fails by itself on a freeze (a watchdog in the test); this is the last resort.
if(TEST python.test_simulation_threads)
  set_tests_properties(python.test_simulation_threads PROPERTIES TIMEOUT 150)
endif()
# Every rps example folder on hybridnav.robotarium (about 80 s of CPU; the default run takes three).
option(HYBRIDNAV_LONG_TESTS "Also register the long tests (python.robotarium_examples_all)" OFF)
if(HYBRIDNAV_LONG_TESTS)
  add_test(NAME python.robotarium_examples_all
           COMMAND ${HYBRIDNAV_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_robotarium_examples.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.robotarium_examples_all PROPERTIES
    ENVIRONMENT "PYTHONPATH=${HYBRIDNAV_PYTHON_DIR};HYBRIDNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;HYBRIDNAV_ROBOTARIUM_EXAMPLES=all"
    TIMEOUT 900)
endif()
