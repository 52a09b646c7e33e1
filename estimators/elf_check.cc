#include "estimators/elf_check.h"

#include <elf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

namespace {

#if defined(__x86_64__)
constexpr std::uint16_t kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr std::uint16_t kMachine = EM_AARCH64;
#else
#error "elf_check: add this machine's e_machine"
#endif

// [offset, offset + count x entry) within size, without overflow.
bool Within(std::uint64_t offset, std::uint64_t count, std::uint64_t entry, std::uint64_t size) {
  if (offset > size) return false;
  if (entry != 0 && count > (size - offset) / entry) return false;
  return true;
}

}  // namespace

std::string ElfProblem(const unsigned char* data, std::uint64_t n, std::uint64_t size) {
  if (n > size) n = size;
  if (n < EI_NIDENT || std::memcmp(data, ELFMAG, SELFMAG) != 0) return "not an ELF file";
  if (data[EI_CLASS] != ELFCLASS64) return "not a 64-bit ELF file";
  if (data[EI_DATA] != ELFDATA2LSB) return "not a little-endian ELF file";
  if (n < sizeof(Elf64_Ehdr)) return fmt::format("truncated: {} bytes, shorter than the ELF header", size);
  Elf64_Ehdr h;
  std::memcpy(&h, data, sizeof h);
  if (h.e_type != ET_DYN) return "not a shared object (ELF type is not ET_DYN)";
  if (h.e_machine != kMachine) return fmt::format("built for another machine (e_machine {}, this is {})", h.e_machine, kMachine);
  if (h.e_phnum == 0) return "no program headers";
  if (h.e_phentsize != sizeof(Elf64_Phdr)) return fmt::format("program header entries of {} bytes, expected {}", h.e_phentsize, sizeof(Elf64_Phdr));
  if (!Within(h.e_phoff, h.e_phnum, h.e_phentsize, size))
    return fmt::format("truncated: the program headers end past the file's {} bytes", size);
  if (!Within(h.e_phoff, h.e_phnum, h.e_phentsize, n)) return "the program headers lie beyond the part of the file read";
  if (h.e_shnum != 0) {
    if (h.e_shentsize != sizeof(Elf64_Shdr)) return fmt::format("section header entries of {} bytes, expected {}", h.e_shentsize, sizeof(Elf64_Shdr));
    if (!Within(h.e_shoff, h.e_shnum, h.e_shentsize, size))
      return fmt::format("truncated: the section headers end past the file's {} bytes", size);
  }
  for (std::uint16_t i = 0; i < h.e_phnum; ++i) {
    Elf64_Phdr p;
    std::memcpy(&p, data + h.e_phoff + static_cast<std::uint64_t>(i) * sizeof p, sizeof p);
    if (p.p_type == PT_NULL) continue;
    if (!Within(p.p_offset, 1, p.p_filesz, size))
      return fmt::format("truncated: segment {} ends at byte {}, past the file's {} bytes", i, p.p_offset + p.p_filesz, size);
  }
  return "";
}

void CheckElfSharedObject(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("plugin '{}': cannot open it", path));
  const std::streamoff end = in.tellg();
  if (end < 0) throw InputError(fmt::format("plugin '{}': cannot read its size", path));
  const auto size = static_cast<std::uint64_t>(end);
  const std::uint64_t n = std::min(size, kElfHeadBytes);
  std::vector<unsigned char> bytes(n);
  in.seekg(0);
  if (n && !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(n)))
    throw InputError(fmt::format("plugin '{}': cannot read it", path));
  const std::string problem = ElfProblem(bytes.data(), n, size);
  if (!problem.empty()) throw InputError(fmt::format("plugin '{}' is not a shared library for this machine: {}", path, problem));
}

}  // namespace mubench
