# The source tree checked: every #include against the layer graph, every path a doc cites exists.
hybridnav_add_test(test_layers SOURCES test_layer_order.cpp test_doc_paths.cpp LIBS)

# The C++ lines of the branch's change (or of the last commit) follow .clang-format; skipped (77)
# without git, clang-format or the base commit. Nothing else of the tree is checked.
add_test(NAME format_touched_lines COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-format.sh --ctest)
set_tests_properties(format_touched_lines PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
