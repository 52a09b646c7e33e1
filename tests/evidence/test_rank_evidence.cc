// The evidence around a ranking, shown on the suites themselves
// (docs/metrics.md, "Rank groups"): twins of `lm` that a ranking must not
// separate, shifted copies it must, and the stability of the ranking between
// two disjoint sets of instances. Test code: the estimators below are
// registered by this test process, not by the project.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "benchmarks/harness/rank_tests.h"
#include "benchmarks/harness/ranking.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "core/friction_range.h"
#include "core/rng.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

// `lm` with its claims moved by `shift` + `jitter` x U(-1, 1), the same on mu
// and both ends of its interval, clipped to the friction range: one draw per
// job (kPerJob), or a new draw at each new answer (kPerAnswer: a change of
// status, mu, mu_lower or mu_upper). The draws are seeded by the job's first
// sample, so jobs draw independently and a rerun draws the same.
enum class Draw { kPerJob, kPerAnswer };

class ShiftedLm : public MuEstimator {
 public:
  // The raw lm (its own answers): the registry puts the claim guard around
  // the shifted answers, once, as around lm itself.
  ShiftedLm(double shift, double jitter, Draw draw) : base_(FindEstimator("lm")->create({})), shift_(shift), jitter_(jitter), draw_(draw) { Reset(); }
  void Reset() override {
    base_->Reset();
    seeded_ = false;
    have_last_ = false;
  }
  MuEstimate Update(const TireSample& s) override {
    if (!seeded_) {
      std::uint64_t h = 1469598103934665603ull;
      for (double v : {s.t_s, s.fy_n, s.fz_n, s.alpha_rad}) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      rng_ = Rng(h);
      offset_ = Next();
      seeded_ = true;
    }
    MuEstimate e = base_->Update(s);
    const bool same = have_last_ && e.status == last_.status && e.mu == last_.mu && e.mu_lower == last_.mu_lower && e.mu_upper == last_.mu_upper;
    if (draw_ == Draw::kPerAnswer && have_last_ && !same) offset_ = Next();
    last_ = e;
    have_last_ = true;
    auto move = [&](std::optional<double>& v) {
      if (v) v = ClipToFrictionRange(*v + offset_);
    };
    move(e.mu);
    move(e.mu_lower);
    move(e.mu_upper);
    return e;
  }

 private:
  double Next() { return shift_ + jitter_ * (2.0 * rng_.Uniform() - 1.0); }
  std::unique_ptr<MuEstimator> base_;
  double shift_, jitter_;
  Draw draw_;
  double offset_ = 0;
  Rng rng_{1};
  bool seeded_ = false;
  MuEstimate last_;
  bool have_last_ = false;
};

std::string Register(const std::string& name, double shift, double jitter, Draw draw = Draw::kPerJob) {
  if (!FindEstimator(name)) {
    EstimatorInfo info;
    info.name = name;
    info.description = "test only: lm with its claims shifted";
    info.kind = "online";
    info.options = [] { return J::object(); };
    info.create = [shift, jitter, draw](const OptionMap&) -> std::unique_ptr<MuEstimator> { return std::make_unique<ShiftedLm>(shift, jitter, draw); };
    RegisterEstimator(std::move(info));
  }
  return name;
}

std::string ShiftName(double shift) { return fmt::format("test_lm_shift_{}{:03.0f}", shift < 0 ? "m" : "p", std::abs(shift) * 1000); }

const RankRow* Find(const std::vector<RankRow>& rows, const std::string& est, const std::string& force) {
  for (const auto& r : rows)
    if (r.estimator == est && r.force == force) return &r;
  return nullptr;
}

// The paired differences of two rows' job scores (a - b), job by job.
std::vector<NestedValue> Differences(const J& results, const std::string& a, const std::string& b, const std::string& force) {
  std::map<std::string, std::pair<double, NestedValue>> first;
  std::vector<NestedValue> out;
  for (const auto& j : results["jobs"]) {
    if (j["force"] != force || !j["score"].is_number()) continue;
    const std::string est = j["estimator"].get<std::string>();
    if (est != a && est != b) continue;
    const std::string key = EntryOf(j) + "/" + std::to_string(j.value("instance", 0)) + "/" + j["wheel"].get<std::string>();
    auto it = first.find(key);
    if (it == first.end()) {
      first[key] = {est == a ? 1.0 : -1.0, {EntryOf(j), std::to_string(j.value("instance", 0)), j["wheel"].get<std::string>(), j["score"].get<double>()}};
    } else {
      NestedValue v = it->second.second;
      v.value = it->second.first * (v.value - j["score"].get<double>());
      out.push_back(v);
    }
  }
  return out;
}

Suite PaperChicane(std::uint64_t seed, int instances, const std::vector<std::string>& forces) {
  return ParseSuite(fmt::format("name: twins\ndescription: the paper's chicane\ndatasets:\n  - {{label: paper-chicane, scenario: chicane, roads: [dry, wet, snow, ice], "
                                "mode: concat, seed: {}, instances: {}}}\nforces: [{}]\nwheels: [fl, rl]\nestimators:\n  - {{name: lm}}\n",
                                seed, instances, fmt::join(forces, ", ")),
                    "test suite");
}

TEST(RankEvidence, ANoisyTwinOfLmSharesItsGroupAndAnExactTwinItsAnswers) {
  // `lm` with an independent shift of at most +-0.005 on each job's claims,
  // over 10 suite seeds of the paper's chicane (10 instances x 2 wheels each,
  // ukf forces): in one group with `lm` and the 95 % interval of the mean
  // difference holding 0 on at least 9 of the 10 seeds; the same for a twin
  // that draws a new shift at every new answer. (Under a proper score noise
  // on a forecast costs in expectation, by the score's convexity, so a twin
  // is a little worse in truth: about 0.1 points here when every job drew
  // the same sequence of shifts, which 3 of 10 seeds separated.)
  const std::string twin = Register("test_lm_noisy_twin", 0.0, 0.005, Draw::kPerJob);
  const std::string per_answer = Register("test_lm_noisy_answers", 0.0, 0.005, Draw::kPerAnswer);
  int together = 0, together_answers = 0, answers_separated = 0, answers_ci_off_zero = 0;
  const int seeds = 10;
  for (int seed = 1; seed <= seeds; ++seed) {
    Suite suite = PaperChicane(static_cast<std::uint64_t>(seed), 10, {"ukf"});
    suite.estimators.push_back({"lm-again", "lm", {}});
    suite.estimators.push_back({twin, twin, {}});
    suite.estimators.push_back({per_answer, per_answer, {}});
    const J results = BuildResults(suite, RunSuite(suite, {.jobs = 2}), 0, 1);
    const auto rows = Rank(results);
    const RankRow* lm = Find(rows, "lm", "ukf");
    const RankRow* again = Find(rows, "lm-again", "ukf");
    const RankRow* noisy = Find(rows, twin, "ukf");
    const RankRow* answers = Find(rows, per_answer, "ukf");
    ASSERT_TRUE(lm && again && noisy && answers);
    EXPECT_EQ(lm->n_jobs, 20u);
    // The exact twin: a second label of lm gives the same answers.
    EXPECT_TRUE(again->same_answers_as == "lm" || lm->same_answers_as == "lm-again") << "seed " << seed;
    EXPECT_TRUE(noisy->same_answers_as.empty()) << "seed " << seed;
    const auto ci = HierarchicalBootstrapCi(Differences(results, twin, "lm", "ukf"));
    const auto ci_answers = HierarchicalBootstrapCi(Differences(results, per_answer, "lm", "ukf"));
    together += lm->SharesGroupWith(*noisy) && ci.first <= 0.0 && ci.second >= 0.0;
    answers_separated += !lm->SharesGroupWith(*answers);
    together_answers += lm->SharesGroupWith(*answers) && ci_answers.first <= 0.0 && ci_answers.second >= 0.0;
    answers_ci_off_zero += ci_answers.first > 0.0 || ci_answers.second < 0.0;
    ::testing::Test::RecordProperty(fmt::format("seed{}", seed),
                                    fmt::format("lm {:.3f} twin {:.3f} groups {}/{} difference [{:.4f}, {:.4f}]; per-answer twin {:.3f} "
                                                "group {} difference [{:.4f}, {:.4f}]",
                                                *lm->score.value(), *noisy->score.value(), lm->rank_group, noisy->rank_group, ci.first, ci.second,
                                                *answers->score.value(), answers->rank_group, ci_answers.first, ci_answers.second));
  }
  EXPECT_GE(together, 9) << "of " << seeds << " seeds";
  ::testing::Test::RecordProperty("together", together);
  ::testing::Test::RecordProperty("per_answer_separated", answers_separated);
  ::testing::Test::RecordProperty("per_answer_interval_off_zero", answers_ci_off_zero);
  EXPECT_GE(together_answers, 9) << "of " << seeds << " seeds";
  std::printf("noisy twin (one shift per job): with lm on %d of %d seeds; per-answer twin: separated on %d, difference interval off 0 on %d\n",
              together, seeds, answers_separated, answers_ci_off_zero);
}

struct Separation {
  bool separated = false;  ///< the pair's test rejects after the correction
  bool below = false;      ///< and the shifted row's mean is below lm's
  double p = NAN;          ///< Bonferroni-adjusted p of the pair (>= Holm's)
  double score = NAN, lm_score = NAN;
};

// Runs `suite` with lm shifted by each of `shifts` besides its own rows, and
// tests each shifted row against lm alone, as if it were the one row added
// to the suite: the paired Wilcoxon test on their common jobs, its p times
// the number of pairs of the table with that row (r (r + 1) / 2 for r rows
// of the suite's own): Bonferroni, never below Holm's adjustment, so a pair
// separated here is separated in the leaderboard's groups too.
std::map<double, std::map<std::string, Separation>> Shifts(Suite suite, const std::vector<double>& shifts, J* results_out) {
  for (double s : shifts) suite.estimators.push_back({ShiftName(s), Register(ShiftName(s), s, 0.0), {}});
  const J results = BuildResults(suite, RunSuite(suite, {.jobs = 2}), 0, 1);
  const auto rows = Rank(results);
  std::map<ForceTable, double> own;
  for (const auto& r : rows)
    if (r.estimator.rfind("test_", 0) != 0) own[r.table] += 1;
  std::map<double, std::map<std::string, Separation>> out;
  for (double s : shifts)
    for (const auto& force : suite.forces) {
      const RankRow* lm = Find(rows, "lm", force);
      const RankRow* shifted = Find(rows, ShiftName(s), force);
      if (!lm || !shifted) continue;
      std::vector<double> d;
      double sum = 0;
      for (const auto& v : Differences(results, ShiftName(s), "lm", force)) d.push_back(v.value), sum += v.value;
      const double r = own[ForceTableOf(force)];
      Separation& sep = out[s][force];
      sep.p = std::min(1.0, WilcoxonSignedRankP(d) * r * (r + 1) / 2);
      sep.separated = sep.p < kRankAlpha;
      sep.below = sep.separated && sum < 0;
      sep.score = *shifted->score.value();
      sep.lm_score = *lm->score.value();
    }
  if (results_out) *results_out = results;
  return out;
}

// The smallest shift of one sign the ranking separates from lm, and which
// side of lm it lands on.
std::string SmallestSeparated(const std::map<double, std::map<std::string, Separation>>& sep, const std::string& force, double sign) {
  double best = NAN;
  for (const auto& [s, by_force] : sep)
    if (s * sign > 0 && by_force.count(force) && by_force.at(force).separated && !(std::abs(s) >= std::abs(best))) best = s;
  if (std::isnan(best)) return "none of those tried";
  return fmt::format("{:+.3f} ({} lm)", best, sep.at(best).at(force).below ? "below" : "above");
}

void Report(const std::string& suite, const std::map<double, std::map<std::string, Separation>>& sep, const std::vector<std::string>& forces) {
  for (const auto& force : forces) {
    const std::string line = fmt::format("smallest shift separated: {} up, {} down", SmallestSeparated(sep, force, +1.0),
                                         SmallestSeparated(sep, force, -1.0));
    std::string ps;
    for (const auto& [s, by_force] : sep)
      if (by_force.count(force)) {
        const Separation& x = by_force.at(force);
        ps += fmt::format(" {:+.3f}: {:.2f} against lm's {:.2f}, p {:.2g}{};", s, x.score, x.lm_score, x.p, x.separated ? " separated" : "");
      }
    ::testing::Test::RecordProperty(suite + "." + force, line + ";" + ps);
    std::printf("%s on %s: %s;%s\n", suite.c_str(), force.c_str(), line.c_str(), ps.c_str());
  }
}

const std::vector<double> kShifts = {-0.05, -0.02, -0.01, -0.005, 0.005, 0.01, 0.02, 0.05};

TEST(RankEvidence, PaperSeparatesAShiftOfFiveHundredthsAndItsRankingHoldsAcrossInstances) {
  // The paper suite as shipped (every row, its 40 instances on two wheels)
  // plus lm with its whole claim shifted.
  J results;
  const Suite paper = LoadSuite("paper");
  const auto sep = Shifts(paper, kShifts, &results);
  // Either shift is separated from lm on every force source. +0.05 ranks
  // below lm everywhere; -0.05 below it on truth forces, where lm is
  // calibrated, while on observer forces lm claims too much grip and a lower
  // claim scores better (reported, not asserted: it is lm's fault, not the ranking's).
  for (const auto& force : paper.forces) {
    for (double s : {-0.05, 0.05}) {
      ASSERT_TRUE(sep.at(s).count(force));
      const Separation& x = sep.at(s).at(force);
      EXPECT_TRUE(x.separated) << "shift " << s << " on " << force << ": Holm p " << x.p;
      if (s > 0 || force == "truth") {
        EXPECT_TRUE(x.below) << "shift " << s << " on " << force << ": " << x.score << " against " << x.lm_score;
      }
    }
  }
  Report("paper", sep, paper.forces);
  // Kendall's tau-b between even and odd instances, over the suite's own rows.
  J own = results;
  J jobs = J::array();
  for (const auto& j : results["jobs"])
    if (j["estimator"].get<std::string>().rfind("test_", 0) != 0) jobs.push_back(j);
  own["jobs"] = jobs;
  const SplitHalfStability st = StabilityOf(own);
  EXPECT_EQ(st.rows, 50u);
  // Measured 0.752 (production rows 0.577, truth 1.000). Before the claim guard
  // 0.883 (production 0.817): the guard makes more rows answer alike (intervals
  // raised to the same bound, wide ones without their point), and rows closer
  // than the 0.1 rounding are ties that the halves order differently.
  EXPECT_GE(st.tau_all, 0.7);
  ::testing::Test::RecordProperty("paper.kendall_tau_b", std::to_string(st.tau_all));
  for (const auto& [t, tau] : st.tau) ::testing::Test::RecordProperty(std::string("paper.kendall_tau_b.") + ForceTableKey(t), std::to_string(tau));
  std::printf("paper: Kendall tau-b even/odd instances %.3f over %zu rows", st.tau_all, st.rows);
  for (const auto& [t, tau] : st.tau) std::printf("; %s %.3f", ForceTableKey(t), tau);
  std::printf("\n");
}

TEST(RankEvidence, QuickReportsTheShiftsItSeparates) {
  // quick's 12 jobs per row: what it can separate is reported, not asserted
  // (docs/metrics.md, "Rank groups").
  const Suite quick = LoadSuite("quick");
  J results;
  const auto sep = Shifts(quick, kShifts, &results);
  EXPECT_EQ(sep.size(), kShifts.size());
  Report("quick", sep, quick.forces);
}

}  // namespace
}  // namespace mubench
