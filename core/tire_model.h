#pragma once
// Tire force models used as the simulator's truth. Each is a function of the
// vertical load, the longitudinal slip ratio, the slip angle and the road's
// friction, with combined slip, and none exceeds the friction limit:
// sqrt(Fx^2 + Fy^2) <= mu Fz for every input.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mubench {

struct TireForces {
  double fx_n = 0.0;  ///< longitudinal, tire frame, positive forward (drive)
  double fy_n = 0.0;  ///< lateral, tire frame; positive slip angle gives negative force
};

struct TireParams {
  double cornering_stiffness_n_per_rad = 60000.0;  ///< C_alpha at nominal load
  double nominal_load_n = 4000.0;                  ///< Fz0: load at which C_alpha is given
  /// Truth stiffness relative to the nominal value the dataset reports (1 = as
  /// reported; 0.9 = 10 % softer, the stiffness trap of DESIGN.md).
  double stiffness_scale = 1.0;
  /// Load dependence of C_alpha: C(Fz) = C0 sin(2 atan(Fz/(p Fz0))) / sin(2 atan(1/p))
  /// (MF 5.2's Kya form); 0 keeps C_alpha constant.
  double load_sensitivity_p = 2.0;
  double longitudinal_stiffness_per_n = 16.0;  ///< C_kappa / Fz (N per unit slip, per N of load)
  double mf_shape_lateral = 1.3;               ///< Magic Formula C_y
  double mf_curvature_lateral = -0.5;          ///< Magic Formula E_y (< 1)
  double mf_shape_longitudinal = 1.65;         ///< Magic Formula C_x
  double mf_curvature_longitudinal = -0.5;     ///< Magic Formula E_x (< 1)

  /// Cornering stiffness of the truth at load fz_n (N/rad).
  double CorneringStiffness(double fz_n) const;
  bool IsValid(std::string* error) const;
};

class TireModel {
 public:
  virtual ~TireModel() = default;
  /// Forces at load fz_n (N), slip ratio kappa, slip angle alpha_rad, friction mu.
  virtual TireForces Forces(double fz_n, double kappa, double alpha_rad, double mu) const = 0;
  virtual std::string_view name() const = 0;
};

/// Names of the tire models: magic_formula, dugoff, brush.
const std::vector<std::pair<std::string, std::string>>& TireModelNames();
/// Creates a model by name; throws InputError on an unknown name.
std::unique_ptr<TireModel> CreateTireModel(const std::string& name, const TireParams& params);

}  // namespace mubench
