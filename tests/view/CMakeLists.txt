# view/ tests: served paths, methods and ports, the page data against the run folder (Catch2), and
# the page in a real browser (Debian's chromium through playwright-core: browser_view.js, which
# exits 77, skipped, when chromium or view/web/node_modules is absent). Its screenshots are in
# build/tests/view/browser/.
hybridnav_add_test(test_view SOURCES test_view.cpp LIBS hybridnav_view hybridnav_engine PkgConfig::HTTPLIB)

find_program(HYBRIDNAV_NODE NAMES node nodejs)
set(HYBRIDNAV_BROWSER_CASES run overlay campaign live html python)
foreach(case IN LISTS HYBRIDNAV_BROWSER_CASES)
  if(HYBRIDNAV_NODE)
    add_test(NAME view.browser.${case}
             COMMAND ${HYBRIDNAV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_view.js $<TARGET_FILE:hybridnav>
                     ${PROJECT_SOURCE_DIR}/view/web/node_modules ${CMAKE_CURRENT_BINARY_DIR}/browser/${case} ${case}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME view.browser.${case} COMMAND sh -c "echo 'SKIPPED: node is missing (scripts/install-deps.sh)'; exit 77")
  endif()
  set_tests_properties(view.browser.${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS browser)
  if(case STREQUAL "python" AND HYBRIDNAV_PYTHON_DIR)
    # The live page of Python's Simulation(live=True) and Robotarium(show_figure=True) (tests/view/live_*.py).
    set_tests_properties(view.browser.${case} PROPERTIES
                         ENVIRONMENT "HYBRIDNAV_PYTHONPATH=${HYBRIDNAV_PYTHON_DIR};HYBRIDNAV_PYTHON=${HYBRIDNAV_PYTHON_EXECUTABLE}")
  endif()
endforeach()
