# One control tick of the navigation controller (f, l and the jump test) for N robots.
hybridnav_add_bench(bench_controller SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_controller.cpp
  ${PROJECT_SOURCE_DIR}/tests/controller/test_allocation_counter.cpp LIBS hybridnav_controller)
target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
