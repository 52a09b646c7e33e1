# Google Benchmark programs. Each also runs in CTest as a smoke test with a tiny
# minimum time; timings are reported, never asserted.
file(GLOB MUBENCH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${MUBENCH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mubench_lib benchmark::benchmark)
  add_test(NAME smoke.${name} COMMAND ${name} --benchmark_min_time=0.001)
  set_tests_properties(smoke.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "MUBENCH_BENCH_SMOKE=1")
endforeach()

# The observers' accuracy table of docs/observers.md (not a timing program).
add_executable(observer_table observer_table.cc)
target_link_libraries(observer_table PRIVATE mubench_lib)
add_test(NAME smoke.observer_table COMMAND observer_table --quick)
set_tests_properties(smoke.observer_table PROPERTIES TIMEOUT 300)
