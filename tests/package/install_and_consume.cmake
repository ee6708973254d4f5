# cmake -DBUILD_DIR=... -DCONSUMER_DIR=... -DWORK_DIR=... -DSCENARIO=... -P install_and_consume.cmake
# Installs BUILD_DIR into WORK_DIR/prefix, builds CONSUMER_DIR against it and runs the result.
file(REMOVE_RECURSE ${WORK_DIR})
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(STEP_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

run_step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
foreach(f bin/hybridnav include/hybridnav/engine/simulation.hpp include/hybridnav/engine/run_pipeline.hpp
          include/hybridnav/controller/controller.hpp
          lib/cmake/hybridnav/hybridnavConfig.cmake lib/cmake/hybridnav/hybridnavTargets.cmake)
  if(NOT EXISTS ${WORK_DIR}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
run_step("configure the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
         -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
run_step("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run_step("run the consumer" ${WORK_DIR}/build/consumer ${SCENARIO} ${WORK_DIR}/run)
if(NOT STEP_OUTPUT MATCHES "consumer: 3 robots, [0-9]+ ticks, hybrid controller, V [^,]+, pipeline ok, [1-9][0-9]* snapshots")
  message(FATAL_ERROR "unexpected consumer output: ${STEP_OUTPUT}")
endif()
message(STATUS "${STEP_OUTPUT}")
run_step("the installed hybridnav" ${WORK_DIR}/prefix/bin/hybridnav validate ${SCENARIO})
