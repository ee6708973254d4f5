# The Robotarium's sensors: a physics tick with and without the range rays, the IMU/encoder
# update, and rps's range geometry (engine/robot_sensors.hpp, worlds/robotarium_sensors.hpp).
hybridnav_add_bench(bench_sensors SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_sensors.cpp LIBS hybridnav_engine)
