// `grid`: the seed's window cost (Dugoff, eq. 5 of Ghandour et al. 2010)
// minimised by brute force: the cost on a grid of mu, then a golden-section
// search in the grid cell around the best point. It needs no derivative and
// no start, and it cannot stop in a local minimum coarser than the grid, so it
// is an independent check of the `exact` solver (the same minimum within the
// tolerance) and a small example of a plugin: a window solver wrapped by
// mubench's own sliding-window adapter, which gives it the statuses, the
// excitation test, the bound and the road-change detection of the built-in
// window estimators.
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "estimators/plugin.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace {

struct GridOptions {
  mubench::SlidingWindowOptions window;
  mubench::ExcitationOptions excitation;
  double mu_min = 0.01;   ///< lower end of the grid (1)
  double mu_max = 2.0;    ///< upper end of the grid (1)
  double grid_step = 0.01;  ///< spacing of the grid (1)
  double tolerance = 1e-5;  ///< width at which the golden-section search stops (1)

  void Bind(mubench::OptionBinder& b) {
    window.Bind(b);
    excitation.Bind(b);
    b.Add("mu_min", &mu_min, "lower end of the grid");
    b.Add("mu_max", &mu_max, "upper end of the grid");
    b.Add("grid_step", &grid_step, "spacing of the grid");
    b.Add("tolerance", &tolerance, "width at which the golden-section search in the best cell stops");
  }
  bool IsValid(std::string* error) const {
    if (!window.IsValid(error) || !excitation.IsValid(error)) return false;
    if (!(mu_min > 0 && mu_min < mu_max && mu_max <= 10)) {
      *error = "expected 0 < mu_min < mu_max <= 10";
      return false;
    }
    if (!(grid_step > 0 && (mu_max - mu_min) / grid_step <= 1e5)) {
      *error = "expected grid_step > 0 with at most 1e5 grid points";
      return false;
    }
    if (!(tolerance > 0 && tolerance < grid_step)) {
      *error = "expected 0 < tolerance < grid_step";
      return false;
    }
    return true;
  }
};

class GridSolver : public mubench::WindowSolver {
 public:
  explicit GridSolver(const GridOptions& o) : o_(o) {}

  mubench::WindowFit Fit(const mubench::DugoffWindow& w) override {
    mubench::WindowFit fit;
    const int n = static_cast<int>(std::floor((o_.mu_max - o_.mu_min) / o_.grid_step + 1e-9));
    double best_cost = std::numeric_limits<double>::infinity();
    int best = 0;
    // Strictly smaller only: on the flat part above every breakpoint the
    // lowest grid point there wins, which the adapter reads as a bound.
    for (int i = 0; i <= n; ++i) {
      const double c = w.Cost(Point(i));
      if (c < best_cost) {
        best_cost = c;
        best = i;
      }
    }
    fit.iterations = n + 1;
    double lo = Point(best > 0 ? best - 1 : 0), hi = Point(best < n ? best + 1 : n);
    // Golden section in the cells beside the best point (the cost is
    // unimodal there unless two minima lie within one grid step).
    const double g = (std::sqrt(5.0) - 1) / 2;
    double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    double ca = w.Cost(a), cb = w.Cost(b);
    while (hi - lo > o_.tolerance) {
      if (ca <= cb) {
        hi = b;
        b = a;
        cb = ca;
        a = hi - g * (hi - lo);
        ca = w.Cost(a);
      } else {
        lo = a;
        a = b;
        ca = cb;
        b = lo + g * (hi - lo);
        cb = w.Cost(b);
      }
      ++fit.iterations;
    }
    const double refined = (lo + hi) / 2;
    const double refined_cost = w.Cost(refined);
    fit.mu = refined_cost <= best_cost ? refined : Point(best);
    fit.cost = std::min(refined_cost, best_cost);
    fit.ok = std::isfinite(fit.cost);
    fit.message = fit.ok ? "grid minimum, refined by golden section" : "the cost is not finite";
    return fit;
  }

  std::pair<double, double> Range() const override { return {o_.mu_min, o_.mu_max}; }

 private:
  double Point(int i) const { return o_.mu_min + i * o_.grid_step; }
  GridOptions o_;
};

void Register(mubench::PluginRegistrar& r) {
  mubench::EstimatorInfo info;
  info.name = "grid";
  info.description = "the seed's Dugoff window cost minimised on a grid of mu, refined by golden section (example plugin)";
  info.kind = "window";
  info.options = [] {
    GridOptions o;
    mubench::OptionBinder b;
    o.Bind(b);
    return b.Describe();
  };
  info.create = [](const mubench::OptionMap& options) -> std::unique_ptr<mubench::MuEstimator> {
    const auto o = mubench::ParseOptions<GridOptions>(options, "grid");
    return std::make_unique<mubench::SlidingWindowEstimator>(std::make_unique<GridSolver>(o), o.window, o.excitation);
  };
  r.AddEstimator(std::move(info));
}

}  // namespace

MUBENCH_PLUGIN("mubench-grid-example", Register)
