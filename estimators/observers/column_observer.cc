#include "estimators/observers/column_observer.h"

namespace mubench {

TireStates ColumnObserver::Update(const SensorSample& s) {
  TireStates out;
  for (int w = 0; w < kNumWheels; ++w) {
    TireState& t = out.tires[w];
    t.fy_n = truth_ ? s.true_fy[w] : s.fy[w];
    t.fz_n = truth_ ? s.true_fz[w] : s.fz[w];
    t.alpha_rad = truth_ ? s.true_alpha[w] : s.alpha[w];
    t.fx_n = truth_ ? s.true_fx[w] : s.fx[w];
    t.mz_nm = truth_ ? s.true_mz[w] : s.mz[w];
    t.kappa = truth_ ? s.true_kappa[w] : s.kappa[w];
    // The truth has no noise; a hub's measured forces have some, of a size the
    // dataset does not say (NaN: the claim guard measures it).
    t.var_fy = t.var_fz = t.var_alpha = truth_ ? 0.0 : kNaN;
  }
  out.vx = s.vx;
  out.steer_torque = s.steer_torque;  // a sensor with either source: there is no noise-free column of it
  return out;
}

}  // namespace mubench
