# render/ benchmarks: frame rendering, PNG encoding, snapshot and video-frame throughput.
hybridnav_add_bench(bench_render SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_render.cpp LIBS hybridnav_render)
