#include "estimators/ceres_lm.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

namespace {

// All residuals of the window in one block: eps_k = y_model_k(mu) - y_k.
struct DugoffResiduals {
  explicit DugoffResiduals(const DugoffWindow* w) : w_(w) {}
  template <typename T>
  bool operator()(T const* const* params, T* residuals) const {
    const T& mu = params[0][0];
    const auto& terms = w_->terms();
    for (std::size_t k = 0; k < terms.size(); ++k) {
      const DugoffTerm& t = terms[k];
      if (mu >= T(t.breakpoint))
        residuals[k] = T(t.lin - t.y);
      else
        residuals[k] = mu * (T(t.a) - T(t.b) * mu) - T(t.y);
      if (t.w != 1.0) residuals[k] *= T(std::sqrt(t.w));  // the fit's weight (DugoffWindow::ApplyWeights)
    }
    return true;
  }
  const DugoffWindow* w_;
};

}  // namespace

void CeresLmOptions::Bind(OptionBinder& b) {
  window.Bind(b);
  excitation.Bind(b);
  bounds.Bind(b);
  b.Add("max_iterations", &max_iterations, "Ceres max_num_iterations");
  b.Add("function_tolerance", &function_tolerance, "Ceres function_tolerance (relative cost change)");
  b.Add("parameter_tolerance", &parameter_tolerance, "Ceres parameter_tolerance (relative step)");
  b.Add("gradient_tolerance", &gradient_tolerance, "Ceres gradient_tolerance");
}

bool CeresLmOptions::IsValid(std::string* error) const {
  if (!window.IsValid(error) || !excitation.IsValid(error) || !bounds.IsValid(error)) return false;
  if (max_iterations < 1 || !(function_tolerance > 0) || !(parameter_tolerance > 0) || !(gradient_tolerance > 0)) {
    if (error) *error = "max_iterations >= 1 and positive tolerances expected";
    return false;
  }
  return true;
}

WindowFit CeresLmSolver::Fit(const DugoffWindow& w) {
  WindowFit fit;
  double mu = o_.bounds.mu_init;
  ceres::Problem problem;
  auto* cost = new ceres::DynamicAutoDiffCostFunction<DugoffResiduals, 4>(new DugoffResiduals(&w));
  cost->AddParameterBlock(1);
  cost->SetNumResiduals(static_cast<int>(w.size()));
  problem.AddResidualBlock(cost, nullptr, &mu);
  problem.SetParameterLowerBound(&mu, 0, o_.bounds.mu_min);
  problem.SetParameterUpperBound(&mu, 0, o_.bounds.mu_max);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o_.max_iterations;
  so.function_tolerance = o_.function_tolerance;
  so.parameter_tolerance = o_.parameter_tolerance;
  so.gradient_tolerance = o_.gradient_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.mu = mu;
  fit.cost = summary.final_cost;
  fit.message = summary.message;
  fit.ok = summary.termination_type == ceres::CONVERGENCE;
  return fit;
}

std::unique_ptr<MuEstimator> CreateCeresLm(const OptionMap& options) {
  const auto o = ParseOptions<CeresLmOptions>(options, "ceres_lm");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<CeresLmSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
