#pragma once
// Wheel indices and suffixes (dataset-format.md): fl, fr, rl, rr are the seed
// paper's 11, 12, 21, 22.
#include <array>
#include <optional>
#include <string_view>

namespace mubench {

inline constexpr int kNumWheels = 4;
enum Wheel : int { kFL = 0, kFR = 1, kRL = 2, kRR = 3 };
inline constexpr std::array<std::string_view, kNumWheels> kWheelNames = {"fl", "fr", "rl", "rr"};

inline constexpr bool IsFront(int w) { return w == kFL || w == kFR; }
inline constexpr bool IsLeft(int w) { return w == kFL || w == kRL; }

inline std::optional<int> WheelFromName(std::string_view name) {
  for (int w = 0; w < kNumWheels; ++w)
    if (kWheelNames[w] == name) return w;
  return std::nullopt;
}

}  // namespace mubench
