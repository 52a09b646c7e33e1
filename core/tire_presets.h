#pragma once
// Named tire truths: a tire family (TireModelNames) and the values of its shape
// parameters. A preset sets every shape key of its family (so the name says
// the whole curve) and leaves the vehicle-related keys (stiffness_scale,
// longitudinal_stiffness_per_n, load_sensitivity_p) as they are. The plain
// family names are choices too: they change the family only.
#include <string>
#include <utility>
#include <vector>

#include "core/tire_model.h"

namespace mubench {

struct TirePreset {
  std::string name;
  std::string model;        ///< the family, a TireModelNames() name
  std::string description;  ///< one line
  std::vector<std::pair<std::string, double>> params;  ///< TireParams keys and values
};

/// The built-in presets, in listing order.
const std::vector<TirePreset>& TirePresets();
/// A preset by name, or nullptr.
const TirePreset* FindTirePreset(const std::string& name);
/// Every name `--tire` accepts: the presets, then the family names.
std::string TireChoiceNames();
/// Resolves a preset or family name: sets *model to the family and applies the
/// preset's values to *params. InputError naming `where` and the valid names
/// for an unknown name. Returns true when `name` was a preset.
bool ApplyTireChoice(const std::string& name, std::string* model, TireParams* params, const std::string& where);

}  // namespace mubench
