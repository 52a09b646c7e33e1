#pragma once
// Progress of a run on stderr (docs/cli.md): on a terminal, a bar redrawn in
// place (jobs done, rate, time left), at most ten times a second; otherwise
// one line every `every` jobs and at the end, so that logs stay short.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace mubench {

class Progress {
 public:
  /// `every` = 0 prints nothing (unless `terminal`).
  Progress(std::size_t total, bool terminal, std::size_t every, std::FILE* out = stderr);
  /// A job finished (any thread).
  void Done();
  /// The text of the state after `done` jobs in `elapsed_s` seconds (tests).
  static std::string Line(std::size_t done, std::size_t total, double elapsed_s, bool bar);

 private:
  std::size_t total_, every_;
  bool terminal_;
  std::FILE* out_;
  std::mutex mu_;
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace mubench
