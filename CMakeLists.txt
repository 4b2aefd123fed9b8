cmake_minimum_required(VERSION 3.22)
project(cort VERSION 0.1.0 LANGUAGES CXX)

# Release with -O3 unless told otherwise: every figure we quote is measured on this build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CORT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CORT_BUILD_BENCHMARKS "Build cort-bench (Google Benchmark)" ON)
# libFuzzer targets (tests/fuzz), clang only: the whole build is then instrumented and
# sanitized, so it goes in a build folder of its own (tools/fuzz.sh).
option(CORT_BUILD_FUZZERS "Build the libFuzzer targets (tests/fuzz; clang only)" OFF)

# Real evaluation data used by the data-driven tests and benchmarks; tests skip when absent.
set(CORT_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding kitti/ and mot15/ evaluation data")

# The version every binary reports, in --version and in the "version" field of every --stats JSON:
# the project version, plus `git describe` of the source tree when it is a git checkout. Taken at
# configure time: re-run CMake (or tools/build.sh) after a commit to refresh it.
set(CORT_VERSION_STRING "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --tags
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                  OUTPUT_VARIABLE CORT_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE CORT_GIT_RESULT ERROR_QUIET)
  if(CORT_GIT_RESULT EQUAL 0 AND NOT CORT_GIT_DESCRIBE STREQUAL "")
    set(CORT_VERSION_STRING "${PROJECT_VERSION} (git ${CORT_GIT_DESCRIBE})")
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# bin, etc (sysconfdir) and share under the install prefix (cmake --install; docs/operating.md).
include(GNUInstallDirs)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CORT_BUILD_FUZZERS)
  include(tests/fuzz/sanitizers.cmake)
endif()

add_subdirectory(common)
# services/ first: tools/ builds cort-replay and cort-record only when cort_dds exists.
add_subdirectory(services)
add_subdirectory(tools)

include(cmake/install.cmake)

if(CORT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CORT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
