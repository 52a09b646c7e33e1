// Dataset reader and writer (dataset-format.md): round trip, every error of the
// spec from a corpus of broken files, and the quirks a valid file may have.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/dataset_io.h"
#include "core/error.h"
#include "datasets/simulator.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::ReadText;
using testing::TempDir;

const std::string kData = MUBENCH_TEST_DATA;

TEST(DatasetIo, RoundTripIsByteIdentical) {
  TempDir dir;
  SimulationConfig cfg = testing::CleanConfig("chicane", "wet");
  cfg.noise = true;
  cfg.scenario_params["duration_s"] = 1.0;
  const Dataset ds = Simulate(cfg);
  WriteDataset(ds, dir / "a");
  const Dataset back = ReadDataset(dir / "a");
  WriteDataset(back, dir / "b");
  EXPECT_EQ(ReadText(dir / "a.csv"), ReadText(dir / "b.csv"));
  // The name is part of the metadata, so only the csv and the rest of the json compare.
  std::string ja = ReadText(dir / "a.json"), jb = ReadText(dir / "b.json");
  EXPECT_EQ(ja, jb);
  ASSERT_EQ(back.rows(), ds.rows());
  ASSERT_EQ(back.names(), ds.names());
  for (std::size_t c = 0; c < ds.num_columns(); ++c)
    for (std::size_t r = 0; r < ds.rows(); ++r) ASSERT_EQ(back.column(c)[r], ds.column(c)[r]) << ds.names()[c] << " row " << r;
}

TEST(DatasetIo, NumbersRoundTripExactly) {
  TempDir dir;
  Dataset ds;
  ds.meta.name = "numbers";
  const std::vector<double> t = {0.0, 1e-300, 0.1, 1.0 / 3.0, 12345.678901234567, 1e20};
  const std::vector<double> v = {-0.0, 5e-324, -1.7976931348623157e308, kNaN, 2.5e-7, 42.0};
  ds.AddColumn("t", t);
  for (const char* n : {"ax", "ay", "yaw_rate", "steer", "vx"}) ds.AddColumn(n, v);
  WriteDataset(ds, dir / "n");
  const Dataset back = ReadDataset(dir / "n");
  for (std::size_t r = 0; r < t.size(); ++r) {
    EXPECT_EQ(back.Get("t")[r], t[r]);
    if (std::isnan(v[r]))
      EXPECT_TRUE(std::isnan(back.Get("ax")[r]));
    else
      EXPECT_EQ(back.Get("ax")[r], v[r]);
  }
  EXPECT_TRUE(std::signbit(back.Get("ax")[0]));  // -0 stays -0
}

TEST(DatasetIo, ValidQuirksAreAccepted) {
  std::vector<std::string> warnings;
  const Dataset ds = ReadDataset(kData + "/valid/quirks", &warnings);
  EXPECT_EQ(ds.rows(), 2u);
  EXPECT_EQ(ds.comments.size(), 2u);
  EXPECT_DOUBLE_EQ(ds.Get("ax")[0], 1e-3);
  EXPECT_DOUBLE_EQ(ds.Get("ax")[1], 0.1);  // leading '+'
  EXPECT_TRUE(std::isnan(ds.Get("ay")[0]));  // "nan"
  EXPECT_TRUE(std::isnan(ds.Get("ay")[1]));  // empty
  EXPECT_TRUE(std::isnan(ds.Get("fz_fl")[1]));  // empty load: not available, not an error
  EXPECT_DOUBLE_EQ(ds.Get("steer")[1], -2.5e-3);
  EXPECT_DOUBLE_EQ(ds.Get("my_extra")[1], 2.0);  // unknown column kept
  ASSERT_EQ(warnings.size(), 2u);  // one for the unknown column, one for the unknown key
  EXPECT_NE(warnings[0].find("unknown_thing"), std::string::npos);
  EXPECT_NE(warnings[1].find("my_extra"), std::string::npos);
  EXPECT_EQ(ds.meta.vehicle.defaulted_keys.count("roll_inertia_kgm2"), 1u);
}

TEST(DatasetIo, EveryBrokenFileIsRejectedWithItsPlace) {
  std::ifstream man(kData + "/broken/MANIFEST");
  ASSERT_TRUE(man);
  std::string line;
  int cases = 0;
  while (std::getline(man, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto bar = line.find('|');
    ASSERT_NE(bar, std::string::npos) << line;
    const std::string name = line.substr(0, bar), expected = line.substr(bar + 1);
    const std::string stem = kData + "/broken/" + name;
    try {
      (void)ReadDataset(stem);
      ADD_FAILURE() << name << ": accepted, expected: " << expected;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(expected), std::string::npos) << name << ": got '" << msg << "', expected '" << expected << "'";
      EXPECT_EQ(msg.rfind(kData + "/broken/" + name + ".", 0), 0u) << name << ": message does not start with the file: " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << name << ": not one line";
    }
    ++cases;
  }
  EXPECT_GE(cases, 20);
}

TEST(DatasetIo, StemAcceptsEitherExtension) {
  EXPECT_EQ(StemOf("a/b.csv"), "a/b");
  EXPECT_EQ(StemOf("a/b.json"), "a/b");
  EXPECT_EQ(StemOf("a/b"), "a/b");
}

TEST(DatasetIo, WriterLeavesNoTemporaryFiles) {
  TempDir dir;
  SimulationConfig cfg = testing::CleanConfig("straight");
  cfg.scenario_params["duration_s"] = 0.1;
  WriteDataset(Simulate(cfg), dir / "s");
  EXPECT_TRUE(std::filesystem::exists(dir / "s.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "s.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "s.csv.tmp"));
  EXPECT_FALSE(std::filesystem::exists(dir / "s.json.tmp"));
}

// A dataset pair whose CSV is `csv` and whose JSON is a valid minimal one.
std::string WritePair(const TempDir& dir, const std::string& name, const std::string& csv) {
  std::ofstream(dir / (name + ".json")) << ReadText(kData + "/broken/duplicate_column.json");
  std::ofstream(dir / (name + ".csv"), std::ios::binary) << csv;
  return dir / name;
}

std::string Header(std::size_t columns) {
  std::string h = "t,ax,ay,yaw_rate,steer,vx";
  for (std::size_t i = 6; i < columns; ++i) h += ",x" + std::to_string(i);
  return h + "\n";
}

std::string Row(std::size_t columns, int i) {
  std::string r = std::to_string(i) + ",0,0,0,0,10";
  for (std::size_t k = 6; k < columns; ++k) r += ",1";
  return r + "\n";
}

TEST(DatasetIo, HeaderColumnLimit) {
  TempDir dir;
  // At the limit: read (through the name index; a linear search per column made 10^5 columns take 27 s).
  const Dataset ok = ReadDataset(WritePair(dir, "wide", Header(kMaxColumns) + Row(kMaxColumns, 0)));
  EXPECT_EQ(ok.num_columns(), kMaxColumns);
  EXPECT_TRUE(ok.Has("x9999"));
  try {
    (void)ReadDataset(WritePair(dir, "wider", Header(kMaxColumns + 1) + Row(kMaxColumns + 1, 0)));
    ADD_FAILURE() << "accepted " << kMaxColumns + 1 << " columns";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wider.csv:1: header: more than 10000 columns"), std::string::npos) << e.what();
  }
}

TEST(DatasetIo, LineLengthLimit) {
  TempDir dir;
  const std::string huge = "# " + std::string(kMaxLineBytes, 'x') + "\n";
  try {
    (void)ReadDataset(WritePair(dir, "long", huge + Header(6) + Row(6, 0)));
    ADD_FAILURE() << "accepted a line of " << huge.size() << " bytes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("long.csv:1: line longer than 16777216 bytes"), std::string::npos) << e.what();
  }
}

TEST(DatasetIo, CommentLinesDoNotInflateTheReservation) {
  // 200,000 short comment lines before a 2000-column header and 300 rows:
  // the columns are reserved for about the rows that follow, not for
  // file size / (bytes per line including the comments) (which was 17 GB at 10^6).
  TempDir dir;
  std::string csv;
  for (int i = 0; i < 200000; ++i) csv += "#\n";
  csv += Header(2000);
  for (int i = 0; i < 300; ++i) csv += Row(2000, i);
  const Dataset ds = ReadDataset(WritePair(dir, "comments", csv));
  ASSERT_EQ(ds.rows(), 300u);
  EXPECT_LE(ds.column(0).capacity(), 1000u);
}

}  // namespace
}  // namespace mubench
