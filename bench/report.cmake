# Report outputs through the built executable: `render --plots` of a 400 s run, `render --video`
# of a 60 s run at 30 fps (ffmpeg).
hybridnav_add_bench(bench_report SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_report.cpp LIBS)
target_compile_definitions(bench_report PRIVATE HYBRIDNAV_BINARY="$<TARGET_FILE:hybridnav>")
add_dependencies(bench_report hybridnav)
