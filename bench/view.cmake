# The --live observer's cost on the run's own thread (engine::RunObserver -> view::LiveFeed).
hybridnav_add_bench(bench_view SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_view.cpp LIBS hybridnav_view hybridnav_engine)
