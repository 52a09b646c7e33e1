#pragma once
// Checks a plugin file before dlopen maps it: a truncated or foreign file
// must be refused with a message, not crash the loader (dlopen maps the file's
// segments as the headers describe them, and touching a page past the end of
// a truncated file raises SIGBUS). docs/plugins.md, "What is checked".
#include <cstdint>
#include <string>

namespace mubench {

/// Why a file of `file_size` bytes whose first `n` bytes are `head` is not a
/// complete ELF shared object for this machine (64-bit, little-endian,
/// ET_DYN, this build's e_machine, every program and section header and every
/// segment's file extent within the file; the program headers within `head`);
/// empty when it is.
std::string ElfProblem(const unsigned char* head, std::uint64_t n, std::uint64_t file_size);

/// ElfProblem of the file at `path`, reading at most kElfHeadBytes of it:
/// throws InputError naming the file and the problem.
void CheckElfSharedObject(const std::string& path);

/// How much of a plugin file the check reads (bytes): 16 MiB.
inline constexpr std::uint64_t kElfHeadBytes = 16ull << 20;

}  // namespace mubench
