// Fuzz target: the plugin loader's ELF checks (estimators/elf_check.h) on any
// bytes: they must answer (a reason, or none) without reading past the input.
// What they pass is not loaded here: dlopen of a crafted file is the system
// loader's business; the checks are what keep a truncated file from it.
#include "estimators/elf_check.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The same bytes as the whole file, and as the head of a file twice as long.
  (void)mubench::ElfProblem(data, size, size);
  (void)mubench::ElfProblem(data, size, 2 * static_cast<std::uint64_t>(size));
  return 0;
}
