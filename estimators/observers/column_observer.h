#pragma once
// The trivial observers: `truth` returns the true_* columns, `measured` the hub
// columns fy/fz/alpha_*, so every force source goes through one Observer path.
#include "core/observer.h"

namespace mubench {

class ColumnObserver : public Observer {
 public:
  explicit ColumnObserver(bool truth) : truth_(truth) {}
  void Reset(const VehicleParams&) override {}
  TireStates Update(const SensorSample& s) override;

 private:
  bool truth_;
};

}  // namespace mubench
