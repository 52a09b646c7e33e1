# An out-of-tree mubench plugin: one estimator, `grid`, built against an
# installed mubench and loaded with `mubench --plugin`.
#
#   cmake -S examples/plugin -B build/plugin -DCMAKE_PREFIX_PATH=/where/mubench/is/installed
#   cmake --build build/plugin
#   mubench --plugin build/plugin/mubench_grid.so list
cmake_minimum_required(VERSION 3.25)
project(mubench_grid_plugin LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(mubench CONFIG REQUIRED)

# MODULE: loaded with dlopen, never linked. No "lib" prefix: the file is the plugin.
add_library(mubench_grid MODULE grid_estimator.cc)
set_target_properties(mubench_grid PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_compile_options(mubench_grid PRIVATE -Wall -Wextra)
target_link_libraries(mubench_grid PRIVATE mubench::mubench)
