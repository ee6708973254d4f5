# The physics-mode loop against bare Bullet stepping of the same world.
hybridnav_add_bench(bench_loop SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_loop.cpp LIBS hybridnav_engine)
