# The CMake package: install this build into a temporary prefix, then configure, build and run a
# tiny consumer project (tests/package/consumer) against it with find_package(hybridnav).
add_test(NAME package.install_and_consume
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/paper/experiment2.yaml
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 300)
