// The held-out split (docs/metrics.md, "Held-out split"): an estimator that
// memorises the dev split's truth is near the oracle on dev, far below it on
// the test split, and `compare --dev --test` flags it. Test code: the
// memoriser is registered by this process, not by the project.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "benchmarks/harness/compare.h"
#include "benchmarks/harness/ranking.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "core/error.h"
#include "core/force_source.h"
#include "core/wheels.h"
#include "core/sensor_sample.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

// A job is recognised by its first kPrint samples (a car standing straight
// at t = 0 looks alike in every instance on truth forces).
constexpr std::size_t kPrint = 64;

std::uint64_t Mix(std::uint64_t h, const TireSample& s) {
  for (double v : {s.t_s, s.fy_n, s.fz_n, s.alpha_rad}) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

// Per job of the dev split (recognised by its first sample): the truth at every sample.
std::map<std::uint64_t, std::vector<double>>& Memory() {
  static std::map<std::uint64_t, std::vector<double>> m;
  return m;
}

class Memoriser : public MuEstimator {
 public:
  void Reset() override {
    truth_ = nullptr;
    i_ = 0;
    h_ = 1469598103934665603ull;
  }
  MuEstimate Update(const TireSample& s) override {
    if (i_ < kPrint) {
      h_ = Mix(h_, s);
      if (i_ + 1 == kPrint) {
        const auto it = Memory().find(h_);
        truth_ = it == Memory().end() ? nullptr : &it->second;
      }
    }
    MuEstimate e;
    const double mu = i_ < kPrint ? 0.5 : truth_ && i_ < truth_->size() ? (*truth_)[i_] : 0.5;  // a drive it has not seen: a guess
    ++i_;
    if (!std::isfinite(mu)) return e;
    e.status = MuStatus::kConverged;
    e.mu = e.mu_lower = e.mu_upper = mu;
    return e;
  }

 private:
  const std::vector<double>* truth_ = nullptr;
  std::size_t i_ = 0;
  std::uint64_t h_ = 1469598103934665603ull;
};

void Memorise(const Suite& dev) {
  for (const auto& d : dev.datasets) {
    const Dataset ds = BuildSuiteDataset(d);
    const auto sensors = SensorSamples(ds);
    for (const auto& f : dev.forces) {
      auto obs = CreateObserver(f);
      const auto states = RunObserver(*obs, ds.meta.vehicle, sensors);
      for (const auto& w : dev.wheels) {
        const int wheel = *WheelFromName(w);
        const auto samples = TireSamplesFromStates(ds, states, wheel);
        if (samples.size() < kPrint) continue;
        std::uint64_t h = 1469598103934665603ull;
        for (std::size_t i = 0; i < kPrint; ++i) h = Mix(h, samples[i]);
        Memory()[h] = TrueMu(ds, wheel);
      }
    }
  }
}

TEST(HeldOutSplit, AMemoriserOfTheDevSplitIsFlagged) {
  if (!FindEstimator("test_memoriser")) {
    EstimatorInfo info;
    info.name = "test_memoriser";
    info.description = "test only: the dev split's truth, looked up";
    info.kind = "online";
    info.options = [] { return J::object(); };
    info.create = [](const OptionMap&) -> std::unique_ptr<MuEstimator> { return std::make_unique<Memoriser>(); };
    RegisterEstimator(std::move(info));
  }
  Suite dev = ParseSuite("name: split\ndescription: the paper's chicane\ndatasets:\n  - {label: paper-chicane, scenario: chicane, roads: [dry, wet, snow, ice], "
                         "mode: concat, seed: 1, instances: 16}\nforces: [truth, ukf]\nwheels: [fl, rl]\nestimators:\n  - {name: lm}\n  - {name: rls}\n"
                         "  - {name: test_memoriser}\n",
                         "test suite");
  Memorise(dev);
  const Suite test = TestSplitOf(dev, 20261219);
  const J dev_results = BuildResults(dev, RunSuite(dev, {.jobs = 2}), 0, 1);
  const J test_results = BuildResults(test, RunSuite(test, {.jobs = 2}), 0, 1);
  EXPECT_EQ(test_results["provenance"]["split"], "test");
  EXPECT_EQ(test_results["provenance"]["split_seed_hash"], SplitSeedHash(20261219));
  EXPECT_EQ(test_results.dump().find("20261219"), std::string::npos);  // the seed itself is never written
  std::map<std::string, double> dev_score, test_score;
  for (const auto& r : Rank(dev_results))
    if (r.estimator == "test_memoriser") dev_score[r.force] = *r.score.value();
  for (const auto& r : Rank(test_results))
    if (r.estimator == "test_memoriser") test_score[r.force] = *r.score.value();
  for (const char* f : {"truth", "ukf"}) {
    EXPECT_GT(dev_score[f], 95.0) << f;   // the truth as a point: near the oracle's 100
    EXPECT_LT(test_score[f], 50.0) << f;  // a drive it has not seen
  }
  const SplitGap gap = CompareSplits(dev_results, test_results, "dev", "test");
  EXPECT_EQ(gap.rows, 6u);
  EXPECT_NE(std::find(gap.flagged.begin(), gap.flagged.end(), "test_memoriser on truth"), gap.flagged.end()) << gap.markdown;
  EXPECT_NE(std::find(gap.flagged.begin(), gap.flagged.end(), "test_memoriser on ukf"), gap.flagged.end()) << gap.markdown;
  ::testing::Test::RecordProperty("split_gap", gap.markdown);
  std::printf("%s\n", gap.markdown.c_str());
  // The wrong way round is an error, not a table.
  EXPECT_THROW(CompareSplits(test_results, dev_results, "test", "dev"), InputError);
}

}  // namespace
}  // namespace mubench
