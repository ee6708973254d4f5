# Every shipped scenario runs in both modes on its own settings for 10 simulated seconds.
add_test(NAME scenarios.every_file_both_modes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/every_scenario_runs.sh $<TARGET_FILE:hybridnav> 10 60 400)
