# Project-wide target helpers: warnings as errors on project code only.

function(mtp_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror
                                             -Wno-error=deprecated-declarations)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports false -Wrestrict on inlined std::string concatenation at -O3 (GCC PR 105651).
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

# mtp_core_library(NAME area SOURCES ... DEPS ...)
# One CMake target per core area (mtp_<area>), public headers under core/include/mtp/<area>/.
function(mtp_core_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(target mtp_${ARG_NAME})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/core/include)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    mtp_target_defaults(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR}/core/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    target_compile_features(${target} INTERFACE cxx_std_20)
  endif()
  add_library(mtp::${ARG_NAME} ALIAS ${target})
endfunction()

# mtp_add_gtest(NAME name [OWN_MAIN] SOURCES ... DEPS ... [PROPERTIES ...]): one test executable,
# discovered by ctest (OWN_MAIN: the sources bring main(), e.g. to create a QApplication).
function(mtp_add_gtest)
  cmake_parse_arguments(ARG "OWN_MAIN" "NAME" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock)
  if(NOT ARG_OWN_MAIN)
    target_link_libraries(${ARG_NAME} PRIVATE GTest::gtest_main)
  endif()
  target_compile_definitions(${ARG_NAME} PRIVATE
    MTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MTP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    MTP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  mtp_target_defaults(${ARG_NAME})
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ${ARG_PROPERTIES})
endfunction()
