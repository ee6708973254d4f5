cmake_minimum_required(VERSION 3.25)
project(hybridnav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HYBRIDNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HYBRIDNAV_BUILD_TESTS "Build the Catch2 tests" ON)
option(HYBRIDNAV_BUILD_BENCH "Build the Google Benchmark programs (when the library is found)" ON)
option(HYBRIDNAV_WERROR "Treat warnings as errors" OFF)
option(HYBRIDNAV_BUILD_PYTHON "Build the Python module (when pybind11 and the Python headers are found)" ON)

# Warnings and floating-point rules for every target of ours (never -ffast-math). Installed as
# hybridnav::options with the include root and -ffp-contract=off only (no warnings for consumers).
add_library(hybridnav_options INTERFACE)
target_compile_options(hybridnav_options INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow> -ffp-contract=off)
target_compile_features(hybridnav_options INTERFACE cxx_std_20)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports "const char* + std::string" as overlapping memcpy (GCC bug 105329, fixed in 13).
  target_compile_options(hybridnav_options INTERFACE $<BUILD_INTERFACE:-Wno-restrict>)
endif()
if(HYBRIDNAV_WERROR)
  target_compile_options(hybridnav_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
if(HYBRIDNAV_SANITIZE)
  target_compile_options(hybridnav_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined>)
  target_link_options(hybridnav_options INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)
  # GCC 12 reports false maybe-uninitialized warnings inside std::function under -fsanitize.
  target_compile_options(hybridnav_options INTERFACE $<BUILD_INTERFACE:-Wno-maybe-uninitialized>)
endif()
target_include_directories(hybridnav_options INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hybridnav>)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
# Double-precision Bullet; Debian's BulletConfig.cmake has relative paths, so use pkg-config.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# OSMesa alone: linking libGL as well leaves GL_VERSION null.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

# The layer graph, declared once: "LAYER: the layers it may include". tests/layers checks every
# #include of the sources against it, and that the add_subdirectory order below puts each layer
# after the ones it uses. engine/campaigns/ is a layer of its own inside engine/ (the rest of
# engine/ does not include it). The README's Layout section describes it.
set(HYBRIDNAV_LAYER_GRAPH
  "common:"
  "controller: common"
  "worlds: common controller"
  "robots: common worlds"
  "render: common"
  "engine: common controller worlds robots"
  "engine/campaigns: common controller worlds robots engine"
  "pictures: common controller worlds render engine engine/campaigns"
  "view: common controller worlds render engine engine/campaigns pictures"
  "cli: common controller worlds render engine engine/campaigns pictures view"
  "python: common controller worlds render engine pictures view"
)
add_subdirectory(common)
add_subdirectory(controller)
add_subdirectory(worlds)
add_subdirectory(robots)
add_subdirectory(render)
add_subdirectory(engine)
add_subdirectory(pictures)
add_subdirectory(view)
add_subdirectory(cli)
if(HYBRIDNAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# Install rules and the CMake package (find_package(hybridnav) -> hybridnav::engine, ...).
include(cmake/install.cmake)

if(HYBRIDNAV_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()

if(HYBRIDNAV_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()
