#include "estimators/nlopt_fit.h"

#include <map>
#include <vector>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "core/error.h"

namespace mubench {

namespace {

const std::map<std::string, nlopt::algorithm>& Algorithms() {
  static const std::map<std::string, nlopt::algorithm> algs = {
      {"LD_MMA", nlopt::LD_MMA},           {"LD_SLSQP", nlopt::LD_SLSQP},   {"LD_LBFGS", nlopt::LD_LBFGS},
      {"LN_BOBYQA", nlopt::LN_BOBYQA},     {"LN_COBYLA", nlopt::LN_COBYLA}, {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
      {"LN_SBPLX", nlopt::LN_SBPLX},
  };
  return algs;
}

struct Context {
  const DugoffWindow* w;
  int evaluations = 0;
};

double Objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  if (!grad.empty()) {
    double g = 0, h = 0;
    ctx->w->GradientAndCurvature(x[0], &g, &h);
    grad[0] = g;
  }
  return ctx->w->Cost(x[0]);
}

const char* ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    case nlopt::FAILURE: return "failure";
    case nlopt::INVALID_ARGS: return "invalid arguments";
    case nlopt::OUT_OF_MEMORY: return "out of memory";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff limited";
    case nlopt::FORCED_STOP: return "forced stop";
    default: return "unknown result";
  }
}

}  // namespace

void NloptOptions::Bind(OptionBinder& b) {
  window.Bind(b);
  excitation.Bind(b);
  bounds.Bind(b);
  std::vector<std::string> names;
  for (const auto& [n, a] : Algorithms()) names.push_back(n);
  b.Add("algorithm", &algorithm, "NLopt algorithm: LD_* use the gradient, LN_* are derivative-free", names);
  b.Add("xtol_rel", &xtol_rel, "relative tolerance on mu");
  b.Add("ftol_rel", &ftol_rel, "relative tolerance on the cost");
  b.Add("max_evaluations", &max_evaluations, "cost evaluations before giving up (status diverged)");
}

bool NloptOptions::IsValid(std::string* error) const {
  if (!window.IsValid(error) || !excitation.IsValid(error) || !bounds.IsValid(error)) return false;
  if (!Algorithms().count(algorithm)) {
    if (error) *error = fmt::format("unknown algorithm '{}'", algorithm);
    return false;
  }
  if (!(xtol_rel > 0) || !(ftol_rel >= 0) || max_evaluations < 1) {
    if (error) *error = "xtol_rel > 0, ftol_rel >= 0 and max_evaluations >= 1 expected";
    return false;
  }
  return true;
}

WindowFit NloptSolver::Fit(const DugoffWindow& w) {
  WindowFit fit;
  Context ctx{&w};
  std::vector<double> x = {o_.bounds.mu_init};
  double minf = 0;
  try {
    nlopt::opt opt(Algorithms().at(o_.algorithm), 1);
    opt.set_lower_bounds(o_.bounds.mu_min);
    opt.set_upper_bounds(o_.bounds.mu_max);
    opt.set_min_objective(Objective, &ctx);
    opt.set_xtol_rel(o_.xtol_rel);
    opt.set_ftol_rel(o_.ftol_rel);
    opt.set_maxeval(o_.max_evaluations);
    // A first step of a tenth of the range, for the derivative-free methods.
    opt.set_initial_step(0.1 * (o_.bounds.mu_max - o_.bounds.mu_min));
    const nlopt::result r = opt.optimize(x, minf);
    fit.message = ResultName(r);
    fit.ok = r == nlopt::SUCCESS || r == nlopt::STOPVAL_REACHED || r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED;
  } catch (const nlopt::roundoff_limited&) {
    fit.message = "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    fit.message = "forced stop";
  } catch (const std::invalid_argument& e) {
    fit.message = std::string("invalid arguments: ") + e.what();
  } catch (const std::bad_alloc&) {
    fit.message = "out of memory";
  } catch (const std::runtime_error& e) {
    fit.message = std::string("failure: ") + e.what();
  }
  fit.iterations = ctx.evaluations;
  fit.mu = x[0];
  fit.cost = w.Cost(x[0]);
  return fit;
}

std::unique_ptr<MuEstimator> CreateNlopt(const OptionMap& options) {
  const auto o = ParseOptions<NloptOptions>(options, "nlopt");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<NloptSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
