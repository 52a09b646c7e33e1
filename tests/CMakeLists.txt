include(GoogleTest)
file(GLOB MUBENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
add_executable(mubench_tests ${MUBENCH_TEST_SOURCES})
target_link_libraries(mubench_tests PRIVATE mubench_lib GTest::gtest GTest::gtest_main)
target_precompile_headers(mubench_tests PRIVATE ${MUBENCH_PCH} <gtest/gtest.h>)
target_compile_definitions(mubench_tests PRIVATE
  MUBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MUBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MUBENCH_BINARY="$<TARGET_FILE:mubench>")
add_dependencies(mubench_tests mubench)
# Label `fast`: the unit tests and the quick checks, for a development loop
# (ctest --preset release -L fast); the scripts that install packages, build
# plugins or drive a browser are not in it.
gtest_discover_tests(mubench_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS fast)

# Label `evidence`: whole suites run with test-only estimators (twins and
# shifted copies of lm) to show what a ranking separates (docs/metrics.md,
# "Rank groups"). A minute or two in Release; the sanitizer build leaves them
# out (its preset excludes the label: the code paths are the unit tests').
file(GLOB MUBENCH_EVIDENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evidence/test_*.cc)
add_executable(mubench_evidence_tests ${MUBENCH_EVIDENCE_SOURCES})
target_link_libraries(mubench_evidence_tests PRIVATE mubench_lib GTest::gtest GTest::gtest_main)
gtest_discover_tests(mubench_evidence_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS evidence)

# The command line's contract: exit codes and one-line errors.
add_test(NAME cli.contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mubench> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli.contract PROPERTIES TIMEOUT 300)
add_test(NAME cli.hostile_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input_test.sh $<TARGET_FILE:mubench> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli.hostile_input PROPERTIES TIMEOUT 600 LABELS fast)

# Provenance from the build: the header's generator on a throwaway repository,
# --version and results.json against HEAD, history add's refusal of an unknown commit.
add_test(NAME provenance.build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/provenance_test.sh $<TARGET_FILE:mubench> ${CMAKE_SOURCE_DIR})
set_tests_properties(provenance.build PROPERTIES TIMEOUT 300 LABELS fast)

# Out-of-tree plugins: install, build examples/plugin against the prefix, run it.
add_test(NAME plugin.out_of_tree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(plugin.out_of_tree PROPERTIES TIMEOUT 600)

# Includes follow the data flow (one library per layer); the check catches planted violations.
add_test(NAME layering.check COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layering.sh ${CMAKE_SOURCE_DIR})
add_test(NAME layering.self_test COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layering.sh --self-test)
set_tests_properties(layering.check layering.self_test PROPERTIES LABELS fast)

# The HTML dashboard in headless Chromium (installs Debian's chromium when
# missing; exit 77, skipped, when it cannot).
add_test(NAME html.dashboard
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/html_dashboard_test.sh $<TARGET_FILE:mubench> ${CMAKE_SOURCE_DIR})
set_tests_properties(html.dashboard PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
