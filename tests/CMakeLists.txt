# One test executable per layer; each folder mirrors the layer it tests.
# hybridnav_add_test(NAME SOURCES... LIBS ...) builds a Catch2 program and registers its cases with ctest.
function(hybridnav_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} Catch2::Catch2WithMain hybridnav_options)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE HYBRIDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES ENVIRONMENT "HYBRIDNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

foreach(layer layers common controller worlds robots render engine pictures view cli faults python package golden scenarios fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
