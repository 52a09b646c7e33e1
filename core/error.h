#pragma once
// Errors of bad input (files, options, command lines). The command line turns
// an InputError into one line on stderr and exit status 2.
#include <stdexcept>
#include <string>

namespace mubench {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace mubench
