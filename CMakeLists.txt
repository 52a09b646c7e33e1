cmake_minimum_required(VERSION 3.25)
project(mubench VERSION 0.3.0 LANGUAGES CXX)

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
  # libstdc++'s checks: dereferencing an empty std::optional or indexing past a
  # vector's end aborts here instead of reading whatever the stack held.
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)

# One shared library per layer, linked in the data-flow order (DESIGN.md):
#   core <- datasets, core <- observers <- estimators, all <- harness <- cli.
# Shared, so that the estimator and observer registries exist once and a
# plugin (--plugin) registers into the executable's own. --no-undefined makes
# each layer resolve against the layers it lists, so a call against the flow
# fails to link; scripts/check-layering.sh checks the includes.
include(GNUInstallDirs)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")
# Calls inside a library are not routed through the PLT, so that -fPIC costs
# no inlining (the per-sample paths of the estimators).
add_compile_options(-fno-semantic-interposition)
set(MUBENCH_GENERATED ${CMAKE_BINARY_DIR}/generated)
if(MUBENCH_SANITIZE)
  set(MUBENCH_BUILD_FLAVOUR "asan+ubsan")
else()
  set(MUBENCH_BUILD_FLAVOUR "plain")
endif()
configure_file(${CMAKE_SOURCE_DIR}/core/build_config.h.in ${MUBENCH_GENERATED}/core/build_config.h @ONLY)

# Provenance (core/provenance.h): the commit, the tree's state, the build type,
# flavour, compiler and flags, re-read at every build by cmake/provenance.cmake
# (which rewrites the header only when they change), so a rebuild after a
# commit never records the old one.
if(MUBENCH_SANITIZE)
  set(MUBENCH_PROVENANCE_FLAVOUR "asan+ubsan")
elseif(MUBENCH_NATIVE)
  set(MUBENCH_PROVENANCE_FLAVOUR "native")
else()
  set(MUBENCH_PROVENANCE_FLAVOUR "portable")
endif()
get_property(MUBENCH_DIR_OPTIONS DIRECTORY PROPERTY COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" MUBENCH_BUILD_TYPE_UPPER)
string(REPLACE ";" " " MUBENCH_DIR_OPTIONS "${MUBENCH_DIR_OPTIONS}")
set(MUBENCH_PROVENANCE_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${MUBENCH_BUILD_TYPE_UPPER}} ${MUBENCH_DIR_OPTIONS}")
add_custom_target(mubench_provenance
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${MUBENCH_GENERATED}/core/provenance_generated.h
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DFLAVOUR=${MUBENCH_PROVENANCE_FLAVOUR}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" "-DFLAGS=${MUBENCH_PROVENANCE_FLAGS}"
    -P ${CMAKE_SOURCE_DIR}/cmake/provenance.cmake
  BYPRODUCTS ${MUBENCH_GENERATED}/core/provenance_generated.h
  COMMENT "Reading the build's provenance (commit, tree state)"
  VERBATIM)

set(MUBENCH_PCH <algorithm> <cmath> <map> <memory> <optional> <string> <vector> <fmt/format.h> <nlohmann/json.hpp>)
function(mubench_layer name)
  cmake_parse_arguments(L "" "" "DIRS;PUBLIC;PRIVATE" ${ARGN})
  set(globs)
  foreach(d ${L_DIRS})
    list(APPEND globs ${CMAKE_SOURCE_DIR}/${d}/*.cc)
  endforeach()
  file(GLOB srcs CONFIGURE_DEPENDS ${globs})
  add_library(mubench_${name} SHARED ${srcs})
  set_target_properties(mubench_${name} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    EXPORT_NAME ${name})
  target_include_directories(mubench_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<BUILD_INTERFACE:${MUBENCH_GENERATED}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mubench>)
  target_link_libraries(mubench_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  # The headers nearly every unit parses, once per library (off with
  # -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON).
  target_precompile_headers(mubench_${name} PRIVATE ${MUBENCH_PCH})
  if(NOT MUBENCH_SANITIZE)
    # (The sanitizers' runtimes resolve their symbols at load time.)
    target_link_options(mubench_${name} PRIVATE -Wl,--no-undefined)
  endif()
  add_library(mubench::${name} ALIAS mubench_${name})
endfunction()

mubench_layer(core DIRS core PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt Eigen3::Eigen)
add_dependencies(mubench_core mubench_provenance)
mubench_layer(datasets DIRS datasets PUBLIC mubench_core PRIVATE fmt::fmt Eigen3::Eigen yaml-cpp)
add_subdirectory(maps)  # the shipped import maps, embedded into mubench_datasets (datasets/shipped_maps.h)
mubench_layer(observers DIRS estimators/observers PUBLIC mubench_core PRIVATE fmt::fmt Eigen3::Eigen)
mubench_layer(estimators DIRS estimators PUBLIC mubench_observers
  PRIVATE fmt::fmt Eigen3::Eigen Ceres::ceres NLopt::nlopt ${CMAKE_DL_LIBS})
mubench_layer(harness DIRS benchmarks/harness PUBLIC mubench_estimators mubench_datasets
  PRIVATE fmt::fmt Eigen3::Eigen yaml-cpp SQLite::SQLite3)
if(MUBENCH_SANITIZE)
  foreach(layer core datasets observers estimators harness)
    target_compile_options(mubench_${layer} INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(mubench_${layer} INTERFACE -fsanitize=address,undefined)
  endforeach()
endif()

# What a plugin links: the public headers and the layers up to the estimators.
add_library(mubench_plugin_api INTERFACE)
target_link_libraries(mubench_plugin_api INTERFACE mubench_estimators mubench_datasets)
set_target_properties(mubench_plugin_api PROPERTIES EXPORT_NAME mubench)
add_library(mubench::mubench ALIAS mubench_plugin_api)

# Everything, for the executable, the tests and the benchmarks (the harness's
# own third-party headers are private to it, the tests see them through here).
add_library(mubench_lib INTERFACE)
target_link_libraries(mubench_lib INTERFACE mubench_harness
  Eigen3::Eigen Ceres::ceres NLopt::nlopt yaml-cpp fmt::fmt SQLite::SQLite3)

add_executable(mubench cli/main.cc)
file(GLOB MUBENCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/cmd_*.cc)
target_sources(mubench PRIVATE ${MUBENCH_CLI_SOURCES})
target_link_libraries(mubench PRIVATE mubench_lib CLI11::CLI11)

# cmake --install: the executable, the layers' libraries, the public headers
# (those a plugin needs: estimator, observer and plugin interfaces, options,
# registries, dataset types; the list is checked by scripts/check-layering.sh)
# and a CMake package: find_package(mubench CONFIG) gives mubench::mubench.
set(MUBENCH_PUBLIC_HEADERS
  core/dataset.h core/error.h core/friction_range.h core/mu_estimator.h core/observer.h core/options.h core/provenance.h core/quantile.h core/stopwatch.h
  core/sensor_sample.h core/vehicle_params.h core/wheels.h
  estimators/dugoff_window.h estimators/excitation.h estimators/plugin.h estimators/registry.h
  estimators/claim_guard.h estimators/claim_memory.h estimators/sliding_window.h estimators/window_solver.h estimators/observers/observer_registry.h)
foreach(h ${MUBENCH_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mubench/${dir})
endforeach()
install(FILES ${MUBENCH_GENERATED}/core/build_config.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mubench/core)
install(TARGETS mubench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mubench_core mubench_datasets mubench_observers mubench_estimators mubench_harness mubench_plugin_api
  EXPORT mubenchTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mubench)
set(MUBENCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mubench)
install(EXPORT mubenchTargets NAMESPACE mubench:: DESTINATION ${MUBENCH_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/mubenchConfig.cmake.in
  ${CMAKE_BINARY_DIR}/mubenchConfig.cmake INSTALL_DESTINATION ${MUBENCH_CMAKE_DIR})
# A plugin must match the version exactly (the ABI tag checks it again at load time).
write_basic_package_version_file(${CMAKE_BINARY_DIR}/mubenchConfigVersion.cmake COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/mubenchConfig.cmake ${CMAKE_BINARY_DIR}/mubenchConfigVersion.cmake
  DESTINATION ${MUBENCH_CMAKE_DIR})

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
