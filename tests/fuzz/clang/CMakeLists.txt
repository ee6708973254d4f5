# The libFuzzer build (scripts/fuzz.sh, ctest's fuzz.* tests): clang with
# -fsanitize=fuzzer,address,undefined, a project of its own (the main build may use gcc). It
# compiles only what the four targets reach: worlds/ whole, four files of controller/, of common/
# number_text and text_file (and csv_text, file_output and folder_lock with the readers), and from
# engine/, engine/campaigns/ and pictures/ the readers of run folders and campaign folders, and from render/
# the plot data the run plots are built into (palette, color, plot). No Bullet and no
# OSMesa: lld drops the functions of those files that the readers never call (--gc-sections), and
# the two calls into the run pipeline they leave, engine::build_controller and engine::run_pipeline
# from campaign_runner.cpp's execute_planned_run (which merge never reaches), stay unresolved with
# a warning (--warn-unresolved-symbols; a call would jump to address 0, a crash the fuzzer reports).
cmake_minimum_required(VERSION 3.25)
project(hybridnav_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz build needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
get_filename_component(HYBRIDNAV_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)

set(FUZZ_FLAGS -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=undefined -ffunction-sections -fdata-sections -ffp-contract=off)
add_library(hybridnav_options INTERFACE)
target_compile_options(hybridnav_options INTERFACE ${FUZZ_FLAGS} -Wall -Wextra -Wno-unused-parameter)
target_include_directories(hybridnav_options INTERFACE ${HYBRIDNAV_ROOT})

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)

# Of controller/ (and common/'s numbers as text and file reading, which worlds/ gets through
# the controller library), what the loader, the readers and the plots call: numbers, polynomials
# and the controller's names (controller.cpp).
add_library(hybridnav_controller STATIC
  ${HYBRIDNAV_ROOT}/common/number_text.cpp
  ${HYBRIDNAV_ROOT}/common/text_file.cpp
  ${HYBRIDNAV_ROOT}/controller/rational.cpp
  ${HYBRIDNAV_ROOT}/controller/polynomial.cpp
  ${HYBRIDNAV_ROOT}/controller/polynomial_parser.cpp
  ${HYBRIDNAV_ROOT}/controller/controller.cpp)
target_link_libraries(hybridnav_controller PUBLIC hybridnav_options PkgConfig::GMPXX Eigen3::Eigen)
add_subdirectory(${HYBRIDNAV_ROOT}/worlds worlds)
add_library(hybridnav_fuzz_readers STATIC
  ${HYBRIDNAV_ROOT}/common/csv_text.cpp
  ${HYBRIDNAV_ROOT}/common/file_output.cpp
  ${HYBRIDNAV_ROOT}/common/folder_lock.cpp
  ${HYBRIDNAV_ROOT}/engine/run_folder.cpp
  ${HYBRIDNAV_ROOT}/engine/run_folder_contents.cpp
  ${HYBRIDNAV_ROOT}/engine/json_fields.cpp
  ${HYBRIDNAV_ROOT}/engine/run_summary.cpp
  ${HYBRIDNAV_ROOT}/engine/run_output.cpp
  ${HYBRIDNAV_ROOT}/engine/campaigns/campaign_plan.cpp
  ${HYBRIDNAV_ROOT}/engine/campaigns/campaign_collect.cpp
  ${HYBRIDNAV_ROOT}/engine/campaigns/campaign_statistics.cpp
  ${HYBRIDNAV_ROOT}/engine/campaigns/campaign_report.cpp
  ${HYBRIDNAV_ROOT}/engine/campaigns/campaign_runner.cpp
  ${HYBRIDNAV_ROOT}/pictures/run_plots.cpp
  ${HYBRIDNAV_ROOT}/render/palette.cpp
  ${HYBRIDNAV_ROOT}/render/color.cpp
  ${HYBRIDNAV_ROOT}/render/plot.cpp)
target_link_libraries(hybridnav_fuzz_readers PUBLIC hybridnav_worlds hybridnav_controller hybridnav_options
  nlohmann_json::nlohmann_json)

foreach(target scenario polynomial run_folder plan)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE hybridnav_fuzz_readers)
  target_include_directories(fuzz_${target} PRIVATE ${HYBRIDNAV_ROOT}/tests)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fuse-ld=lld
    -Wl,--gc-sections -Wl,--warn-unresolved-symbols)
endforeach()
