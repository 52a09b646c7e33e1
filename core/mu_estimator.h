#pragma once
// The interface every mu_max estimator implements (DESIGN.md, Architecture).
// An estimator sees one tire at a time: the samples of its observer
// (truth, measured hub forces, EKF, UKF) in time order.
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace mubench {

/// What one tire shows at one instant.
struct TireSample {
  double t_s = 0.0;
  double fy_n = 0.0;               ///< lateral force, tire frame (positive alpha gives negative Fy)
  double fz_n = 0.0;               ///< vertical load
  double alpha_rad = 0.0;          ///< slip angle
  double c_alpha_n_per_rad = 0.0;  ///< nominal cornering stiffness (seed hypothesis 3)
  /// The source (an observer) re-initialised here: samples before this one
  /// do not belong with it, and window estimators drop them.
  bool discontinuity = false;
  /// Longitudinal force, tire frame (0 where the source has none): the grip
  /// braking or traction already takes, so that utilisation and the lower
  /// bound use the combined force sqrt(Fx^2 + Fy^2).
  double fx_n = 0.0;
  /// Aligning moment about the tire's vertical axis, ISO signs (positive alpha
  /// gives Mz > 0 below the peak), where the source has it; NaN where not.
  double mz_nm = NAN;
  /// Longitudinal slip ratio where the source has it; NaN where not.
  double kappa = NAN;
  /// Front tires only, where the source passes a steering-column torque on:
  /// the sum of both front tires' aligning moments it implies,
  ///   Mz_fl + Mz_fr = -i (1 + A) T_column + n_mech (Fy_fl + Fy_fr)
  /// (datasets/steering.h inverted without the column friction; Fy from the
  /// same source), and the other front tire's state, for a front-axle model.
  /// NaN where there is no column torque or on a rear tire.
  double axle_mz_nm = NAN;
  double partner_fy_n = NAN, partner_fz_n = NAN, partner_alpha_rad = NAN;
  /// With axle_mz_nm: the road-wheel steering rate (rad/s, the `steer`
  /// column's slope over +-10 samples), which sets the sign of the column
  /// friction left in axle_mz_nm.
  double steer_rate_rad_s = NAN;
  /// The wheel's static load (N), the load at which c_alpha_n_per_rad holds
  /// (the vehicle description's), where the source knows it; NaN where not.
  double nominal_load_n = NAN;
  /// Speed over ground (m/s) where the source knows it (the dataset's `vx`,
  /// else its wheel speeds x R); NaN where not. Claims are held for a
  /// distance driven, not a time (estimators/claim_memory.h).
  double speed_mps = NAN;
  /// The source's variances of Fy, Fz (N^2) and alpha (rad^2) where it gives
  /// them (the observers' `var_fy`, `var_fz`, `var_alpha`); 0 for the truth;
  /// NaN where unknown (a hub's measured forces). They set the noise the
  /// model-free bound allows for (estimators/claim_guard.h).
  double var_fy_n2 = NAN, var_fz_n2 = NAN, var_alpha_rad2 = NAN;
};

enum class MuStatus {
  kConverged,   ///< mu is estimated and the data determines it
  kLowerBound,  ///< the data shows only that mu >= mu_lower
  kNoData,      ///< no usable sample yet
  kDiverged,    ///< the solver failed, or its answer sits at a bound of its range; no estimate
};

std::string_view ToString(MuStatus s);

/// Road class of a friction value: dry >= 0.75 > wet >= 0.4 > snow >= 0.12 > ice.
std::string_view RoadClassOf(double mu);

/// The road classes in the order of `MuEstimate::road_p`, and their limits:
/// class i holds mu in [kRoadClassLower[i], kRoadClassUpper[i]).
inline constexpr int kRoadClasses = 4;
inline constexpr std::array<std::string_view, kRoadClasses> kRoadClassNames = {"dry", "wet", "snow", "ice"};
inline constexpr std::array<double, kRoadClasses> kRoadClassLower = {0.75, 0.4, 0.12, 0.0};
inline constexpr std::array<double, kRoadClasses> kRoadClassUpper = {1e9, 0.75, 0.4, 0.12};
/// Index of mu's class in kRoadClassNames (0 dry ... 3 ice).
int RoadClassIndex(double mu);

/// What the claim guard (estimators/claim_guard.h) did to an answer.
enum class ClaimCheck : unsigned char {
  kKept,          ///< the answer kept the invariants as given
  kPointBelowBound, ///< a converged mu below its span's model-free bound, its interval reaching above it: the point raised to the bound, the interval kept
  kBelowBound,    ///< a converged interval wholly below that bound: now a `lower_bound` at its own lower end
  kTooWide,       ///< a converged interval wider than kMaxConvergedWidth: now an interval without a point
  kUpperDropped,  ///< a bound's upper end below what the data shows: dropped
};

struct MuEstimate {
  std::optional<double> mu;        ///< present exactly when status is kConverged
  MuStatus status = MuStatus::kNoData;
  /// Nominal 90 % interval of mu: with kConverged both ends; with kLowerBound
  /// `mu_lower` is the model-free bound (|F| / Fz) and `mu_upper` is empty.
  std::optional<double> mu_lower, mu_upper;
  int iterations = 0;              ///< solver iterations of the last fit (0 for online steps)
  double final_cost = 0.0;         ///< 1/2 sum of squared force errors of the last fit (N^2)
  std::optional<double> mean_force_error_n;  ///< mean |Fy_model - Fy| of the last fit (seed Table I)
  std::size_t samples_used = 0;     ///< usable samples the last fit (or the run so far) used
  std::size_t samples_skipped = 0;  ///< samples rejected so far (alpha ~ 0, Fz <= 0, NaN, implausible)
  bool fresh = false;               ///< this update produced a new estimate (a window completed, an online step)
  /// This update solved: it did the work a user waits for when an estimate
  /// is due (a window's fit with its excitation test and bound, an online
  /// estimator's excitation assessment), beyond taking the sample.
  bool solved = false;
  /// Wall time of that solve, and of the solver's fit alone within it (ns; 0
  /// when none). Timings, not results: `estimate` does not write them.
  double solve_ns = 0.0, fit_ns = 0.0;
  /// The solve's time on the thread's CPU clock (ns), where SolveTimer
  /// sampled it (core/stopwatch.h); NaN when not sampled or no solve.
  double solve_cpu_ns = std::numeric_limits<double>::quiet_NaN();
  /// Road-state probabilities in the order of kRoadClassNames (dry, wet,
  /// snow, ice), summing to 1, for estimators that have them (multi-model).
  std::optional<std::array<double, kRoadClasses>> road_p;
  /// The estimator found here that the road changed and dropped what it knew
  /// of the old one: the window adapter's change test fired and its refit
  /// confirmed another road; imm's most probable mode left a confident one.
  bool road_change = false;
  /// The estimator's claim had no evidence within its memory (distance
  /// driven, estimators/claim_memory.h) and was replaced by what the samples
  /// since then show alone.
  bool claim_expired = false;
  /// The evidence span: the first and last sample time (s) the claim rests
  /// on (a window's first and last usable sample; an online estimator's
  /// memory). Empty where the estimator gives none: the claim guard then
  /// takes the claim memory's span (docs/estimators.md, "Claims and their
  /// evidence").
  std::optional<double> evidence_from_s, evidence_to_s;
  ClaimCheck claim_check = ClaimCheck::kKept;
};

/// kept, point_below_bound, below_bound, too_wide, upper_dropped.
std::string_view ToString(ClaimCheck c);

/// The widest interval reported as `converged` (mu_upper - mu_lower): a claim
/// whose nominal 90 % interval spans more (two road classes and more) is an
/// interval without a point, reported as `lower_bound` with its `mu_upper`
/// (docs/estimators.md, "Claims and their evidence").
inline constexpr double kMaxConvergedWidth = 0.2;

/// The road state an estimate reports (docs/metrics.md, "Road state"): when
/// converged, the most probable class where the estimator gives
/// probabilities, else the class of mu; with a bound only, the class its
/// interval [mu_lower, mu_upper or infinity) lies in when it lies in one (a
/// bound of 0.75 or more: dry); else -1 (unknown).
int RoadStateIndex(const MuEstimate& e);
/// kRoadClassNames[RoadStateIndex(e)], or "" when unknown.
std::string_view RoadStateOf(const MuEstimate& e);

class MuEstimator {
 public:
  virtual ~MuEstimator() = default;
  virtual void Reset() = 0;
  virtual MuEstimate Update(const TireSample& sample) = 0;
};

/// The samples a Dugoff-based estimator may use: all finite, Fz in (0, 1e6] N,
/// C_alpha in (0, 1e7] N/rad, |alpha| in [alpha_min, 1.5] rad (the seed's
/// singularity test at alpha = 0), |Fy| <= 1e6 N and <= 5 Fz (no tire does more),
/// and a finite |Fx| <= 5 Fz.
bool IsUsable(const TireSample& s, double alpha_min_rad);

}  // namespace mubench
