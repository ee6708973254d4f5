# Benchmarks (Google Benchmark). Each layer adds its programs here; run them from the build tree.
function(hybridnav_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark hybridnav_options)
  target_compile_definitions(${name} PRIVATE HYBRIDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

file(GLOB _bench_includes ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${_bench_includes})
  include(${f})
endforeach()
