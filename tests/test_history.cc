// The run history (benchmarks/harness/history.h): SHA-256, the SQLite store
// (idempotent adds, schema version, bound parameters), run order, and the
// step rule on synthetic series.
#include <sqlite3.h>

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "benchmarks/harness/history.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/sha256.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "test_util.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;
using testing::TempDir;

// The committed paper run, cut to its first `jobs` jobs (still valid results).
J PaperResults(std::size_t jobs = 4) {
  static const J full = ParseJson(testing::ReadText(std::string(MUBENCH_TEST_DATA) + "/../../results/paper/results.json"), "paper");
  J r = full;
  J cut = J::array();
  for (std::size_t i = 0; i < jobs && i < full["jobs"].size(); ++i) cut.push_back(full["jobs"][i]);
  r["jobs"] = cut;
  return r;
}

// A run of `commit` at `date` whose jobs all score `score`.
J RunOf(const std::string& commit, const std::string& date, double score, std::size_t jobs = 3) {
  J r = PaperResults(jobs);
  r["provenance"]["git_commit"] = commit;
  r["provenance"]["git_commit_date"] = date;
  r["provenance"]["date"] = date;
  for (auto& j : r["jobs"]) j["score"] = score;
  return r;
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(History, AddingTheSameRunTwiceAddsNothing) {
  TempDir dir;
  const J r = PaperResults();
  HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kCreate);
  const auto first = db.Add(r, "a.json");
  EXPECT_TRUE(first.added);
  EXPECT_EQ(first.jobs, 4u);
  EXPECT_GT(first.values, 4u * 30);
  const auto second = db.Add(r, "b.json");
  EXPECT_FALSE(second.added);
  EXPECT_EQ(second.run_id, first.run_id);
  // The same content laid out differently is the same run; other content is not.
  const J relaid = ParseJson(r.dump(4), "relaid");
  EXPECT_FALSE(db.Add(relaid, "c.json").added);
  EXPECT_EQ(ResultsContentHash(relaid), first.hash);
  J other = r;
  other["jobs"][0]["score"] = 1.0;
  EXPECT_NE(ResultsContentHash(other), first.hash);
  EXPECT_TRUE(db.Add(other, "d.json").added);
  ASSERT_EQ(db.Runs().size(), 2u);
  EXPECT_EQ(db.Runs()[0].commit, r["provenance"]["git_commit"].get<std::string>());
  EXPECT_EQ(db.Runs()[0].jobs, 4);
  // Still there when opened again, read-only.
  HistoryDb ro(dir / "h.sqlite", HistoryDb::Mode::kReadOnly);
  EXPECT_EQ(ro.Runs().size(), 2u);
  const auto v = ro.JobValues({"score"});
  EXPECT_EQ(v.size(), 8u);
}

TEST(History, ANewerSchemaVersionIsRefused) {
  TempDir dir;
  { HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kCreate); }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "h.sqlite").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version = 2", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  try {
    HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kReadOnly);
    FAIL() << "a newer schema was opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("history schema version 2 is newer than this mubench reads (1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(HistoryDb(dir / "h.sqlite", HistoryDb::Mode::kCreate), InputError);
}

TEST(History, FilesThatAreNotAHistoryAreRefused) {
  TempDir dir;
  testing::WriteText(dir / "text.sqlite", "this is not a database, just some text that is long enough to have a header\n");
  EXPECT_THROW(HistoryDb(dir / "text.sqlite", HistoryDb::Mode::kReadOnly), InputError);
  EXPECT_THROW(HistoryDb(dir / "text.sqlite", HistoryDb::Mode::kCreate), InputError);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "other.sqlite").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE t(x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  EXPECT_THROW(HistoryDb(dir / "other.sqlite", HistoryDb::Mode::kCreate), InputError);
  EXPECT_THROW(HistoryDb(dir / "absent.sqlite", HistoryDb::Mode::kReadOnly), InputError);
  EXPECT_THROW(HistoryDb(dir / "", HistoryDb::Mode::kCreate), InputError);  // a folder
}

TEST(History, LabelsAreBoundParametersNeverSql) {
  TempDir dir;
  const std::string evil = "lm'); DROP TABLE runs;--";
  const std::string quoted = "say \"hi\" it's";
  J r = PaperResults(2);
  r["jobs"][0]["estimator"] = evil;
  r["jobs"][0]["dataset"] = quoted;
  r["suite"] = "x' OR '1'='1";
  HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kCreate);
  ASSERT_TRUE(db.Add(r, "it's \"here\".json").added);
  ASSERT_EQ(db.Runs().size(), 1u);
  EXPECT_EQ(db.Runs()[0].suite, "x' OR '1'='1");
  EXPECT_TRUE(db.Runs("x").empty());  // no injection through the filter either
  const auto means = db.Means("score", evil, "");
  ASSERT_EQ(means.size(), 1u);
  EXPECT_EQ(means[0].estimator, evil);
  bool found = false;
  for (const auto& v : db.JobValues({"score"})) found = found || (v.estimator == evil && v.dataset == quoted);
  EXPECT_TRUE(found);
  EXPECT_TRUE(db.Means("score", "lm' OR '1'='1", "").empty());
  const std::string shown = ShowHistory(db, {}, evil, "", "score");
  EXPECT_NE(shown.find("DROP TABLE runs"), std::string::npos);
}

TEST(History, RunsAreOrderedByCommitDateOrByTheGitTopology) {
  std::vector<HistoryRun> runs(3);
  runs[0].id = 1, runs[0].commit = "cccccccccccc", runs[0].commit_date = "2026-01-03T00:00:00+00:00", runs[0].run_date = "2026-02-01T00:00:00Z";
  runs[1].id = 2, runs[1].commit = "aaaaaaaaaaaa", runs[1].commit_date = "2026-01-01T00:00:00+00:00", runs[1].run_date = "2026-02-02T00:00:00Z";
  runs[2].id = 3, runs[2].commit = "bbbbbbbbbbbb", runs[2].commit_date = "", runs[2].run_date = "2026-01-02T00:00:00Z";  // no commit date: run date
  auto ids = [](const std::vector<HistoryRun>& v) {
    std::vector<std::int64_t> out;
    for (const auto& r : v) out.push_back(r.id);
    return out;
  };
  EXPECT_EQ(ids(OrderRuns(runs, {})), (std::vector<std::int64_t>{2, 3, 1}));
  // git rev-list, newest first: c is older than a here (a rebase, say): topology wins over dates.
  const std::vector<std::string> topo = {"bbbbbbbbbbbb0000", "aaaaaaaaaaaa1111", "cccccccccccc2222"};
  EXPECT_EQ(ids(OrderRuns(runs, topo)), (std::vector<std::int64_t>{1, 2, 3}));
  // A commit missing from the repository: dates for all.
  EXPECT_EQ(ids(OrderRuns(runs, {"aaaaaaaaaaaa1111", "cccccccccccc2222"})), (std::vector<std::int64_t>{2, 3, 1}));
}

TEST(StepDetection, FindsTheChangePointsOfACleanSeries) {
  const std::vector<double> y = {1, 1, 1, 1, 5, 5, 5, 2, 2, 2, 2};
  EXPECT_EQ(StepSegments(y, 0.5), (std::vector<std::size_t>{0, 4, 7}));
  EXPECT_EQ(StepSegments(y, 100), (std::vector<std::size_t>{0}));
  const StepChange s = DetectStep(y, {1.0, false, true});
  EXPECT_TRUE(s.found);
  EXPECT_TRUE(s.regression);
  EXPECT_EQ(s.index, 7u);
  EXPECT_DOUBLE_EQ(s.before, 5);
  EXPECT_DOUBLE_EQ(s.after, 2);
}

TEST(StepDetection, ANoisyScoreStepIsFoundWhereItHappened) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.5);
  int found = 0, right_place = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> y;
    for (int i = 0; i < 30; ++i) y.push_back((i < 20 ? 80.0 : 75.0) + noise(rng));
    const StepChange s = DetectStep(y, {2.0, false, true, 0});
    found += s.found && s.regression;
    right_place += s.found && s.index >= 19 && s.index <= 21;
  }
  EXPECT_EQ(found, 50);
  EXPECT_GE(right_place, 48);
  // The same step upwards is an improvement, not a regression.
  std::vector<double> up;
  for (int i = 0; i < 30; ++i) up.push_back((i < 20 ? 75.0 : 80.0) + noise(rng));
  const StepChange s = DetectStep(up, {2.0, false, true, 0});
  EXPECT_FALSE(DetectStep(up, {2.0, false, true, 5}).found) << "10 commits ago: not recent";
  up.resize(23);
  EXPECT_TRUE(DetectStep(up, {2.0, false, true, 5}).found) << "3 commits ago: recent";
  EXPECT_TRUE(s.found);
  EXPECT_FALSE(s.regression);
}

TEST(StepDetection, NoiseAloneRaisesNoAlarm) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.6);  // 0.3 of the 2-point tolerance
  std::normal_distribution<double> rel(0, 0.01);   // 1 % timing noise against a 5 % threshold
  std::student_t_distribution<double> heavy(3);    // heavy tails: outliers
  int alarms = 0, time_alarms = 0, heavy_alarms = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> y, t, h;
    const int n = 10 + trial % 40;
    for (int i = 0; i < n; ++i) {
      y.push_back(70 + noise(rng));
      t.push_back(2.0 * (1 + rel(rng)));
      h.push_back(70 + 0.3 * heavy(rng));
    }
    alarms += DetectStep(y, {2.0, false, true, 0}).found;
    time_alarms += DetectStep(t, {0.05, true, false, 0}).found;
    // Heavy tails: only a lone outlier at the newest point (it looks like a
    // step at the newest commit) may raise an alarm; one in the middle never does.
    const StepChange hs = DetectStep(h, {2.0, false, true});
    heavy_alarms += hs.found && !(hs.index == h.size() - 1 && std::abs(h.back() - 70) > 2.0);
  }
  EXPECT_EQ(alarms, 0);
  EXPECT_EQ(time_alarms, 0);
  EXPECT_EQ(heavy_alarms, 0);
}

TEST(StepDetection, AnOutlierInTheMiddleIsNotAStep) {
  std::vector<double> y = {70, 70.2, 69.9, 70.1, 70, 55, 70.1, 69.8, 70, 70.2, 70.1};
  EXPECT_FALSE(DetectStep(y, {2.0, false, true}).found);
  y.back() = 60;  // at the newest point: a step at the newest commit, as far as anyone can tell
  EXPECT_TRUE(DetectStep(y, {2.0, false, true}).regression);
}

TEST(StepDetection, RelativeToleranceForTimes) {
  std::vector<double> slower = {10, 10.1, 9.9, 10, 10.05, 11, 11.1, 10.9, 11};  // 10 % slower
  const StepChange s = DetectStep(slower, {0.05, true, false});
  EXPECT_TRUE(s.found);
  EXPECT_TRUE(s.regression);
  EXPECT_EQ(s.index, 5u);
  std::vector<double> slight = {10, 10.1, 9.9, 10, 10.05, 10.3, 10.35, 10.25, 10.3};  // 3 %: under the threshold
  EXPECT_FALSE(DetectStep(slight, {0.05, true, false}).found);
  // Two commits are enough for a clear step (the latest commit is checked at once).
  EXPECT_TRUE(DetectStep({80, 70}, {2.0, false, true}).regression);
  EXPECT_FALSE(DetectStep({80, 79}, {2.0, false, true}).found);
  EXPECT_FALSE(DetectStep({80}, {2.0, false, true}).found);
}

TEST(HistoryCheck, AStepRegressionAcrossCommitsFailsWithATable) {
  TempDir dir;
  HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kCreate);
  for (int c = 0; c < 6; ++c)
    db.Add(RunOf(fmt::format("c{:011d}", c), fmt::format("2026-01-0{}T00:00:00+00:00", c + 1), 80.0 + 0.2 * (c % 2)), "x");
  auto ok = CheckHistory(db, {});
  EXPECT_EQ(ok.exit_code, 0) << ok.table;
  db.Add(RunOf("c00000000006", "2026-01-07T00:00:00+00:00", 70.0), "x");
  db.Add(RunOf("c00000000006", "2026-01-07T00:00:00+00:00", 70.5), "y");  // a second run of the same commit
  const auto bad = CheckHistory(db, {});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.table.find("REGRESSION"), std::string::npos) << bad.table;
  EXPECT_NE(bad.table.find("c00000000005 .. c00000000006"), std::string::npos) << bad.table;
  EXPECT_NE(bad.table.find("| score |"), std::string::npos) << bad.table;
  // The show table lists the runs in commit order.
  const std::string shown = ShowHistory(db, {}, "lm", "", "score");
  EXPECT_LT(shown.find("c00000000000"), shown.find("c00000000006")) << shown;
  EXPECT_NE(shown.find("| truth |"), std::string::npos) << shown;
}

TEST(HistoryCheck, RunsOfAnotherScoreMajorAreNotCompared) {
  TempDir dir;
  HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kCreate);
  for (int c = 0; c < 5; ++c) db.Add(RunOf(fmt::format("d{:011d}", c), fmt::format("2026-01-0{}T00:00:00+00:00", c + 1), 80.0), "x");
  J next = RunOf("d00000000005", "2026-01-06T00:00:00+00:00", 40.0);
  next["score_version"] = std::to_string(std::stoi(VersionMajor(kScoreVersion)) + 1) + ".0";  // scores that mean something else
  db.Add(next, "x");
  const auto c = CheckHistory(db, {});
  EXPECT_EQ(c.exit_code, 0) << c.table;
}

}  // namespace
}  // namespace mubench
