// The run's progress report (benchmarks/harness/progress.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "benchmarks/harness/progress.h"

namespace mubench {
namespace {

TEST(Progress, LineSaysDoneRateAndTimeLeft) {
  EXPECT_EQ(Progress::Line(50, 200, 10.0, false), "mubench run: 50/200 jobs, 5.0 jobs/s, about 30 s left");
  EXPECT_EQ(Progress::Line(200, 200, 125.0, false), "mubench run: 200/200 jobs, 1.6 jobs/s, took 2 min 05 s");
  EXPECT_EQ(Progress::Line(0, 10, 0.0, false), "mubench run: 0/10 jobs, 0.0 jobs/s, about ? left");
  EXPECT_EQ(Progress::Line(1, 1000, 4000.0, true).substr(0, 33), "[" + std::string(30, '.') + "] ");
  EXPECT_EQ(Progress::Line(500, 1000, 1.0, true).substr(0, 17), "[" + std::string(15, '#') + ".");
  EXPECT_NE(Progress::Line(1, 100000, 1.0, false).find("about 27 h 46 min left"), std::string::npos);
}

TEST(Progress, WithoutATerminalOneLineEveryNJobsAndAtTheEnd) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(25, false, 10, f);
    for (int i = 0; i < 25; ++i) p.Done();
  }
  std::rewind(f);
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) text += buf;
  std::fclose(f);
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 3) << text;  // after 10, 20 and the 25th
  EXPECT_NE(text.find("10/25 jobs"), std::string::npos);
  EXPECT_NE(text.find("25/25 jobs"), std::string::npos);
}

TEST(Progress, EveryZeroIsSilent) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(5, false, 0, f);
    for (int i = 0; i < 5; ++i) p.Done();
  }
  EXPECT_EQ(std::ftell(f), 0L);
  std::fclose(f);
}

}  // namespace
}  // namespace mubench
