cmake_minimum_required(VERSION 3.25)
project(mubench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MUBENCH_NATIVE "Optimise for this machine's CPU (-march=native); off keeps the binary portable" OFF)
option(MUBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MUBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MUBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MUBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies the sanitizers)" OFF)

add_compile_options(-Wall -Wextra)
if(MUBENCH_NATIVE)
  add_compile_options(-march=native)
endif()
if(MUBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MUBENCH_FUZZ needs clang (CXX=clang++)")
  endif()
  set(MUBENCH_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MUBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)

# One library holds every unit along the data flow; the executable, tests and
# benchmarks link it.
file(GLOB MUBENCH_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/core/*.cc
  ${CMAKE_SOURCE_DIR}/datasets/*.cc
  ${CMAKE_SOURCE_DIR}/estimators/*.cc
  ${CMAKE_SOURCE_DIR}/estimators/observers/*.cc
  ${CMAKE_SOURCE_DIR}/benchmarks/harness/*.cc)
add_library(mubench_lib STATIC ${MUBENCH_SOURCES})
target_include_directories(mubench_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(mubench_lib PUBLIC
  Eigen3::Eigen Ceres::ceres NLopt::nlopt nlohmann_json::nlohmann_json yaml-cpp fmt::fmt)
add_subdirectory(maps)  # the shipped import maps, embedded into mubench_lib (datasets/shipped_maps.h)

# Provenance of results.json.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE MUBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MUBENCH_GIT_COMMIT)
  set(MUBENCH_GIT_COMMIT "unknown")
endif()
set_source_files_properties(${CMAKE_SOURCE_DIR}/benchmarks/harness/report.cc PROPERTIES COMPILE_DEFINITIONS
  "MUBENCH_GIT_COMMIT=\"${MUBENCH_GIT_COMMIT}\";MUBENCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

add_executable(mubench cli/main.cc)
file(GLOB MUBENCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/cmd_*.cc)
target_sources(mubench PRIVATE ${MUBENCH_CLI_SOURCES})
target_link_libraries(mubench PRIVATE mubench_lib CLI11::CLI11)

enable_testing()
if(MUBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MUBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MUBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
