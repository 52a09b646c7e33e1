#include "core/input_file.h"

#include <sys/stat.h>

#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path));
  auto too_large = [&] {
    return InputError(fmt::format("{}: larger than {} bytes, the limit of {} (docs/cli.md, \"Input limits\")", path, max_bytes, what));
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > max_bytes) throw too_large();
  std::string text;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const auto got = static_cast<std::uint64_t>(in.gcount());
    // JSON and YAML are text: a NUL byte (a device such as /dev/zero, a
    // binary file) is refused at once, not read up to the cap.
    if (const void* nul = std::memchr(buf, 0, static_cast<std::size_t>(got)))
      throw InputError(fmt::format("{}: byte {} is NUL: not a text file ({} is JSON or YAML text)", path,
                                   text.size() + static_cast<std::size_t>(static_cast<const char*>(nul) - buf), what));
    if (text.size() + got > max_bytes) throw too_large();
    text.append(buf, static_cast<std::size_t>(got));
  }
  if (in.bad()) throw InputError(fmt::format("{}: cannot read file", path));
  return text;
}

}  // namespace mubench
