# Failures of the file system, injected: a test-only LD_PRELOAD library makes the n-th write,
# fsync, rename, mkdir or file creation of the real hybridnav fail (ENOSPC, EIO), and the tests
# sweep that over every such call of a run, a render and a sweep; also two writers at once.
add_library(hybridnav_fault_injection MODULE fault_injection.cpp)
target_link_libraries(hybridnav_fault_injection PRIVATE ${CMAKE_DL_LIBS} hybridnav_options)
hybridnav_add_test(test_output_faults SOURCES test_output_faults.cpp LIBS hybridnav_render hybridnav_common
  nlohmann_json::nlohmann_json)
target_compile_definitions(test_output_faults PRIVATE HYBRIDNAV_BINARY="$<TARGET_FILE:hybridnav>"
  HYBRIDNAV_FAULT_LIBRARY="$<TARGET_FILE:hybridnav_fault_injection>")
add_dependencies(test_output_faults hybridnav hybridnav_fault_injection)
