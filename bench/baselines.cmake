# Whole physics runs of the 8-robot swap with each controller (real-time factor).
hybridnav_add_bench(bench_baselines SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_baselines.cpp LIBS hybridnav_engine)
