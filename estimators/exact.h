#pragma once
// `exact`: the global minimiser of the seed's window cost, without iterations.
// The cost is piecewise quartic in mu with breakpoints mu*_k = 2 C|tan a_k|/Fz_k
// (DESIGN.md). Sorted by breakpoint, a sweep from the top keeps suffix sums of
// the quartic's coefficients over the mu-sensitive samples and the constant
// cost of the others; on each piece the stationary points are the real roots
// of a cubic. O(n log n) for the sort, O(n) for the sweep.
// Above the largest breakpoint the cost is flat (no sample depends on mu):
// when the flat part is the global minimum, the window supports only a bound.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace mubench {

struct ExactOptions {
  SlidingWindowOptions window = SeedCostWindow();  ///< unweighted: the seed's cost
  ExcitationOptions excitation;
  double mu_min = 0.01;  ///< lower end of the search (1)
  double mu_max = 2.0;   ///< upper end of the search (1)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class ExactSolver : public WindowSolver {
 public:
  explicit ExactSolver(const ExactOptions& o) : o_(o) {}
  WindowFit Fit(const DugoffWindow& w) override;
  std::pair<double, double> Range() const override { return {o_.mu_min, o_.mu_max}; }

 private:
  ExactOptions o_;
  std::vector<std::pair<double, std::uint32_t>> order_;
};

std::unique_ptr<MuEstimator> CreateExact(const OptionMap& options);

}  // namespace mubench
