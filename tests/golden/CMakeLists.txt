# Golden digests of three short runs' trajectory.csv (golden_runs.sh; digests.txt is committed).
add_test(NAME golden.trajectory_digests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden_runs.sh $<TARGET_FILE:hybridnav>)
