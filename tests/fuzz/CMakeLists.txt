# libFuzzer targets (clang only; configure with -DMUBENCH_FUZZ=ON, see
# scripts/fuzz.sh). The library is built with -fsanitize=fuzzer-no-link plus
# ASan and UBSan by the top-level options; each target links libFuzzer's main.
foreach(target dataset suite scenario results merge import_map elf)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE mubench_lib)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
