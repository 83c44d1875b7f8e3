cmake_minimum_required(VERSION 3.25)
project(mtp-workbench VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Vision-based XY-theta positioning through a dynamic LCD target (MTP)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MTP_BUILD_GUI "Build the Qt6 workbench (widgets, app/workbench)" ON)
option(MTP_BUILD_TESTS "Build the test suite" ON)
option(MTP_BUILD_BENCH "Build mtp-bench (Google Benchmark)" ON)
option(MTP_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Fuzz builds instrument every target (coverage feedback and ASan/UBSan inside the libraries the
# fuzzers drive, not only in the fuzzer's own source); the fuzz targets add the libFuzzer driver.
if(MTP_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MtpTargets)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Version and git hash reach the run files' provenance, `--version` and About. The hash is taken
# at every build (not at configure time): targets that need it include "mtp/GitHash.h" and link
# mtp_git_hash_header.
set(MTP_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(mtp_git_hash
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${MTP_GENERATED_DIR}/mtp/GitHash.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GitHash.cmake
  BYPRODUCTS ${MTP_GENERATED_DIR}/mtp/GitHash.h
  COMMENT "Git commit of the build"
  VERBATIM)
add_library(mtp_git_hash_header INTERFACE)
target_include_directories(mtp_git_hash_header INTERFACE ${MTP_GENERATED_DIR})
add_dependencies(mtp_git_hash_header mtp_git_hash)

# core areas in dependency order: an area may use only the areas before it.
set(MTP_CORE_AREAS base geometry target optics vision control sysid analysis command io hw sim runtime calib)
add_subdirectory(core)
add_subdirectory(firmware)
add_subdirectory(resources)
if(MTP_BUILD_GUI)
  find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets PrintSupport Svg Test)
  find_package(QCustomPlotQt6 REQUIRED)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(MTP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

add_subdirectory(packaging)
