# One tick through the stepping facade (the C++ side of the Python module's per-call overhead).
hybridnav_add_bench(bench_simulation SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_simulation.cpp LIBS hybridnav_engine)
