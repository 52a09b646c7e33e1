#pragma once
// Suites: datasets x force sources x estimators x wheels (YAML). Built-in:
// `paper` (the seed's protocol), `quick` (the CI subset), `tires` and
// `tires-quick` (cross-tire conformance), `roads` (road changes under the car
// at given distances, uniform roads), `full` (every scenario x road x noise x
// seeds, concatenated and continuous).
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "core/options.h"

namespace mubench {

struct SuiteDataset {
  std::string label;                       ///< unique name in the suite
  std::string file;                        ///< a dataset stem, or empty to simulate
  /// Suite key `map`: `file` is a log (a CSV file or a signal folder) read
  /// through this import map (a shipped map's name or a map file;
  /// docs/import.md) instead of a dataset stem.
  std::string import_map;
  std::string scenario = "chicane";
  std::map<std::string, double> params;    ///< scenario parameters
  std::vector<std::map<std::string, double>> road_params;  ///< per-road parameters (concat; from a list value)
  std::vector<std::string> roads = {"dry"};
  std::string mode = "concat";             ///< single, concat, continuous
  std::vector<double> road_start_m;        ///< from `stretches`: where each road begins (m), continuous; empty: equal distances
  std::vector<double> mu_right;            ///< from `stretches`: right-hand friction per road, or empty
  double distance_m = 0.0;                 ///< with stretches: the drive's length (m); 0: last start + one run
  std::uint64_t seed = 1;
  bool noise = true;
  std::string noise_profile = "default";   ///< default or realistic (when noise)
  /// Suite key `drift_scale`: every sensor's slowly drifting bias (the
  /// profile's `drift`) times this factor, in [0, 100] (1: as the profile).
  double drift_scale = 1.0;
  std::map<std::string, double> vehicle_mismatch;  ///< relative errors of the written vehicle
  std::string tire;     ///< tire preset or family (core/tire_presets.h); empty: the default truth
  std::string vehicle;  ///< vehicle preset (datasets/vehicle_presets.h); empty: the default vehicle
  /// Instances (suite key `instances: N`): entry k of N, the label of the
  /// entry as written (empty without instances), and each road's friction
  /// as the instance drew it (empty: the named roads' values).
  int instance = 0;
  std::string instance_of;
  std::vector<double> road_mu;
  /// The truth tire's shape keys an instance drew (TireParams::Keys names),
  /// set after `tire`; empty: the tire as named.
  std::map<std::string, double> tire_params;
  /// What an instance k > 0 perturbs (suite key `instance_axes`), a subset
  /// of kInstanceAxes; `vehicle` only where a suite asks for it.
  std::vector<std::string> instance_axes = {"noise", "speed", "path", "road_mu", "tire"};
};

/// The ranges an instance k > 0 draws from (docs/metrics.md, "Instances"),
/// uniformly: speed x (1 +- kInstanceSpeed), path amplitude x (1 +-
/// kInstanceAmplitude), each named road's mu within its class.
inline constexpr double kInstanceSpeed = 0.10, kInstanceAmplitude = 0.15;
struct MuRange {
  const char* road;
  double lo, hi;
};
inline constexpr MuRange kInstanceMu[] = {{"dry", 0.8, 1.1}, {"wet", 0.45, 0.7}, {"snow", 0.15, 0.3}, {"ice", 0.03, 0.1}};
/// The truth tire's shape parameters an instance draws, per family
/// (docs/tires.md, "Instances"): `key` of a tire of `family` becomes its
/// value as named + spread x U(-1, 1) (`relative`: value x (1 + spread x
/// U(-1, 1))), clamped to [lo, hi]. Dugoff (the seed's model) has no shape
/// parameter.
struct TireShapeRange {
  const char* family;
  const char* key;
  double spread;
  bool relative;
  double lo, hi;
};
inline constexpr TireShapeRange kInstanceTireShape[] = {
    {"magic_formula", "mf_shape_lateral", 0.10, false, 1.05, 1.95},
    {"magic_formula", "mf_curvature_lateral", 0.30, false, -3.0, 0.9},
    {"magic_formula", "mf_shape_longitudinal", 0.10, false, 1.05, 1.95},
    {"magic_formula", "mf_curvature_longitudinal", 0.30, false, -3.0, 0.9},
    {"tmeasy", "tm_peak_slip_lateral", 0.15, true, 0.05, 1.0},
    {"tmeasy", "tm_sliding_slip_lateral", 0.15, true, 0.2, 3.0},
    {"tmeasy", "tm_sliding_ratio_lateral", 0.03, false, 0.5, 1.0},
    {"tmeasy", "tm_peak_slip_longitudinal", 0.15, true, 0.03, 1.0},
    {"tmeasy", "tm_sliding_slip_longitudinal", 0.15, true, 0.1, 3.0},
    {"tmeasy", "tm_sliding_ratio_longitudinal", 0.03, false, 0.5, 1.0},
    {"brush", "sliding_friction_ratio", 0.05, false, 0.5, 1.0},
};
/// The written vehicle's relative errors the `vehicle` axis draws
/// (VehicleMismatch keys), added to the entry's own `vehicle_mismatch`.
struct MismatchRange {
  const char* key;
  double spread;
};
inline constexpr MismatchRange kInstanceVehicleMismatch[] = {{"mass", 0.05}, {"cornering_stiffness", 0.10}, {"cg_position", 0.05}};
/// Every axis an instance can perturb (suite key `instance_axes`).
inline constexpr const char* kInstanceAxes[] = {"noise", "speed", "path", "road_mu", "tire", "vehicle"};
/// Instance k of `entry` (k = 0: the entry as written): its sensor-noise seed
/// from (entry's seed, k), speed, path amplitude and roads' mu drawn from
/// the same, so instance k is the same whatever the number of instances;
/// the truth tire's shape and the written vehicle from streams of their own,
/// so switching one axis off leaves the others' draws as they were.
SuiteDataset InstanceOf(const SuiteDataset& entry, int k);

struct SuiteEstimator {
  std::string label;  ///< name shown in the leaderboard (name, or name[options])
  std::string name;
  OptionMap options;
};

struct Suite {
  std::string name, description;
  std::vector<SuiteDataset> datasets;
  std::vector<std::string> forces = {"truth"};
  std::vector<SuiteEstimator> estimators;
  std::vector<std::string> wheels = {"fl"};
  std::string source_text;  ///< the YAML it came from (hashed into the provenance)
  std::string split = "dev";     ///< dev (as written) or test (TestSplitOf)
  std::string split_seed_hash;   ///< test: SplitSeedHash of the run's seed (the seed itself is never written)
};

/// The held-out split (`run --split test --split-seed S`, docs/metrics.md,
/// "Held-out split"): what the dev split (every committed suite and the gate)
/// never uses. Scenarios: lateral manoeuvres that take the place of a
/// lateral entry's own (chicane, circle, country_road) in some instances.
inline constexpr const char* kHeldOutScenarios[] = {"double_lane_change", "slalom", "sine_steer", "step_steer"};
/// Tire shapes no preset has: a family and its shape keys.
struct HeldOutTire {
  const char* name;
  const char* family;
  std::initializer_list<std::pair<const char*, double>> params;
};
inline const HeldOutTire kHeldOutTires[] = {
    {"heldout-mf-flat", "magic_formula", {{"mf_shape_lateral", 1.5}, {"mf_curvature_lateral", 0.3}, {"mf_shape_longitudinal", 1.5}, {"mf_curvature_longitudinal", 0.2}}},
    {"heldout-tmeasy-soft", "tmeasy", {{"tm_peak_slip_lateral", 0.26}, {"tm_sliding_slip_lateral", 0.9}, {"tm_sliding_ratio_lateral", 0.88}}},
    {"heldout-brush-sliding", "brush", {{"sliding_friction_ratio", 0.9}}},
};
/// The test split of `dev`: every simulated entry becomes as many instances
/// as it had (at least one), all drawn (none is the entry as written) from
/// (the entry's seed, `split_seed`), labelled LABEL@test#k; instance k takes,
/// in turn, the entry's own scenario and tire, each held-out scenario (lateral
/// entries only) and each held-out tire. File entries stay as they are.
Suite TestSplitOf(const Suite& dev, std::uint64_t split_seed);
/// Each row's dev-test gap (`compare --dev DEV --test TEST`): flagged when the
/// gap (dev score - test score) exceeds both kSplitGapPoints and its 95 %
/// interval's half width (the two rows' bootstrap half widths combined).
inline constexpr double kSplitGapPoints = 10.0;
/// FNV-1a of the seed's decimal text (what results record instead of the seed).
std::string SplitSeedHash(std::uint64_t split_seed);

/// A built-in suite by name, or a YAML file. Errors name the file, line and column.
Suite LoadSuite(const std::string& name_or_file);
/// A suite from YAML text; `where` names it in errors (a file path makes
/// relative `file:` entries relative to that file's folder).
Suite ParseSuite(const std::string& text, const std::string& where);
/// Names and descriptions of the built-in suites.
std::vector<std::pair<std::string, std::string>> BuiltinSuites();

}  // namespace mubench
