#include "benchmarks/harness/progress.h"

#include <cmath>

#include <fmt/format.h>

namespace mubench {

namespace {

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  if (t < 60) return fmt::format("{} s", t);
  if (t < 3600) return fmt::format("{} min {:02} s", t / 60, t % 60);
  return fmt::format("{} h {:02} min", t / 3600, (t % 3600) / 60);
}

}  // namespace

Progress::Progress(std::size_t total, bool terminal, std::size_t every, std::FILE* out)
    : total_(total), every_(every), terminal_(terminal), out_(out), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

std::string Progress::Line(std::size_t done, std::size_t total, double elapsed_s, bool bar) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double left = rate > 0 ? static_cast<double>(total - std::min(done, total)) / rate : NAN;
  const std::string when = done >= total ? fmt::format("took {}", Duration(elapsed_s)) : fmt::format("about {} left", Duration(left));
  const std::string text = fmt::format("{}/{} jobs, {:.1f} jobs/s, {}", done, total, rate, when);
  if (!bar) return fmt::format("mubench run: {}", text);
  constexpr int kWidth = 30;
  const int filled = total ? static_cast<int>(kWidth * std::min(done, total) / total) : kWidth;
  return fmt::format("[{}{}] {}", std::string(static_cast<std::size_t>(filled), '#'), std::string(static_cast<std::size_t>(kWidth - filled), '.'), text);
}

void Progress::Done() {
  std::lock_guard<std::mutex> lock(mu_);
  ++done_;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const bool last = done_ == total_;
  if (terminal_) {
    if (!last && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    // \r and the erase-to-end-of-line code redraw the bar in place.
    std::fprintf(out_, "\r%s\033[K%s", Line(done_, total_, elapsed, true).c_str(), last ? "\n" : "");
  } else if (every_ > 0 && (done_ % every_ == 0 || last)) {
    std::fprintf(out_, "%s\n", Line(done_, total_, elapsed, false).c_str());
  }
  std::fflush(out_);
}

}  // namespace mubench
