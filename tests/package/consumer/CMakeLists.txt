# A project outside hybridnav that uses its installed package (tests/package).
cmake_minimum_required(VERSION 3.25)
project(hybridnav_consumer LANGUAGES CXX)
find_package(hybridnav 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE hybridnav::pictures hybridnav::engine hybridnav::controller)
