# The CMake package: install this build into a temporary prefix, then configure, build and run a
# tiny consumer project (tests/package/consumer) against it with find_package(hybridnav).
add_test(NAME package.install_and_consume
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/paper/experiment2.yaml
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 300)
# The Python package: cmake --install into a prefix and into a venv, pip install into a venv
# (reusing this build's extension), a Robotarium example run from the venv (python_install.py).
if(HYBRIDNAV_PYTHON_DIR)
  add_test(NAME package.python_install
           COMMAND ${HYBRIDNAV_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_install.py ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_install_test)
  set_tests_properties(package.python_install PROPERTIES TIMEOUT 300)
endif()
