#pragma once
// Helpers shared by the tests.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/dataset.h"
#include "datasets/simulator.h"

namespace mubench::testing {

/// A fresh folder under the system's temporary folder, removed at destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "mubench-test";
    if (info) name += std::string("-") + info->test_suite_name() + "-" + info->name();
    for (auto& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& leaf) const { return (path_ / leaf).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// A noise-free configuration for physics tests.
inline SimulationConfig CleanConfig(const std::string& scenario, const std::string& road = "dry") {
  SimulationConfig c;
  c.scenario = scenario;
  c.roads = {ParseRoadState(road, "test")};
  c.noise = false;
  return c;
}

}  // namespace mubench::testing
