#pragma once
// Pacejka Magic Formula, the simulator's default truth.
//   F(x) = D sin(C atan(B x - E (B x - atan(B x)))),  D = mu_peak Fz,
//   B = C_alpha(Fz) / (C D) (as MF 5.2: cornering stiffness B C D does not
//   depend on mu; it depends on load, TireParams::CorneringStiffness).
// mu_peak is the road's mu times TireParams::PeakFrictionFactor (1 unless the
// peak falls with load). Shapes: C in (1, 2) (peak reached; sliding level
// sin(C pi/2) D), E < 1 (w = u - E(u - atan u) then increases with u, so the
// peak stays at D wherever E is: E near 1 bends early, E << 0 sharpens the peak).
// Lateral slip x = tan(alpha)/(1+kappa), longitudinal x = kappa/(1+kappa).
// Combined slip by normalised slip: each slip is divided by the slip of its own
// force peak, s = |(sx, sy)|, and each force is its pure curve at s times its
// share sx/s or sy/s. The resultant never exceeds D (both pure forces are at
// most D and the shares' squares add up to one).
// Aligning moment (Pacejka, Tire and Vehicle Dynamics, MF's Mz part):
//   Mz = -t Fy + Mzr,  t = D_t cos(C_t atan(B_t s - E_t (B_t s - atan(B_t s)))) cos(alpha),
// with the combined normalised slip s above (so the trail shrinks with the
// longitudinal slip, as MF's equivalent slip alpha_t,eq does, and B_t scales
// with 1 / mu like MF 5.2's LKY / LMUY), D_t = a(Fz) / 3 (TireParams::
// ContactHalfLength), B_t such that t = 0 at s = mf_trail_zero_slip. The
// residual moment Mzr and the moment of Fx about the contact centre (s Fx) are
// 0: with no camber and no conicity Mzr is small, and the lateral offset of Fx
// is not modelled.
#include <memory>

#include "core/tire_model.h"

namespace mubench {

class MagicFormulaTire : public TireModel {
 public:
  explicit MagicFormulaTire(const TireParams& p);
  TireForces ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  TireForces ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  /// The pneumatic trail (m) at load fz_n and combined normalised slip s, cos(alpha) excluded.
  double Trail(double fz_n, double s) const;
  double PeakFriction(double fz_n, double mu_road) const override;
  std::string_view name() const override { return "magic_formula"; }

  /// The value u = B x at which sin(C atan(u - E(u - atan u))) peaks.
  static double PeakArgument(double c, double e);

  /// The shape sin(C atan(u - E(u - atan u))) of one direction, u >= 0: below
  /// kMaxU, u times a piecewise polynomial interpolant of shape(u) / u (built in
  /// long double at the Chebyshev nodes, checked at construction to within a
  /// relative kMaxError of the formula, else not used); above kMaxU and where
  /// the table is off, the formula itself. The table takes one polynomial where
  /// the formula takes two arc tangents and a sine.
  class Shape {
   public:
    Shape(double c, double e);
    double operator()(double u) const;
    /// The formula in double (what the table stands for).
    static double Exact(double u, double c, double e);
    bool tabulated() const { return coef_ != nullptr; }
    /// Largest |table / formula - 1| found between the nodes (long double formula).
    double max_table_error() const;

    static constexpr double kMaxU = 16.0;       ///< the table covers u in [0, kMaxU)
    static constexpr int kPieces = 256;          ///< pieces of width kMaxU / kPieces
    static constexpr int kCoefficients = 9;      ///< Chebyshev coefficients per piece
    static constexpr double kMaxError = 1e-13;   ///< largest accepted |table / formula - 1|

    struct Table;

   private:
    double c_, e_;
    std::shared_ptr<const Table> table_;  // shared by every tire with the same (C, E)
    const double* coef_ = nullptr;        // the table's coefficients; null: the formula
  };

 private:
  TireParams p_;
  double u_peak_y_;
  double u_peak_x_;
  Shape shape_y_;
  Shape shape_x_;
  // Constants of ForcesTan (the constructor says what they are).
  double kx_ = 0.0, ky_ = 0.0, c0_ = 0.0, kc_ = 0.0, inv_p_fz0_ = 0.0;
  bool load_sensitive_ = false;
  double trail_b_ = 0.0;  // B_t per unit of normalised slip
  /// B_x / u_peak_x per unit of kappa/(1+kappa) times mu_peak: kx_, times mu^q
  /// where the slip stiffness falls on slippery roads.
  double KappaScale(double mu) const {
    return p_.longitudinal_stiffness_mu_exponent == 0.0 ? kx_ : kx_ * p_.LongitudinalStiffnessPerN(mu) / p_.longitudinal_stiffness_per_n;
  }
  // The normalised combined slip of ForcesTan (0 where there is no force).
  double NormalisedSlip(double fz_n, double kappa, double tan_alpha, double mu) const;
};

}  // namespace mubench
