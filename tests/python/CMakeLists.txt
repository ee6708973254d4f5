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
# numpy's float64 sin/cos/arctan2 from glibc in rps, so that the export's cuts step as hybridnav
# does bit for bit (tests/python/robotarium_export_check.py, GLIBC_ELEMENTARY_ENV).
if(TEST python.test_robotarium_export AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_property(TEST python.test_robotarium_export APPEND PROPERTY ENVIRONMENT
               "NPY_DISABLE_CPU_FEATURES=AVX512F AVX512_SKX")
endif()
if(TEST python.test_robotarium_examples)
  set_tests_properties(python.test_robotarium_examples PROPERTIES TIMEOUT 900)
endif()
