#pragma once
// What `mubench inspect` prints: duration, sample rate, optional columns, peak
// lateral acceleration and, per tire and road segment, how much of the grip
// the tire used (utilisation u = |Fy| / (mu Fz), DESIGN.md: mu is observable
// only where u > 0.5).
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dataset.h"
#include "core/wheels.h"

namespace mubench {

struct TireUtilisation {
  double peak = 0.0;        ///< max u over the segment
  double share_above_half = 0.0;  ///< fraction of samples with u > 0.5
  bool known = false;       ///< truth (or forces and segment mu) available
};

struct SegmentSummary {
  Segment segment;
  std::size_t samples = 0;
  double peak_abs_ay_mps2 = 0.0;
  std::array<TireUtilisation, kNumWheels> tires;
};

struct DatasetSummary {
  std::string name;
  std::size_t rows = 0;
  double duration_s = 0.0;
  double sample_rate_hz = 0.0;  ///< from the median time step
  double peak_abs_ay_mps2 = 0.0;
  std::vector<std::string> optional_present;
  std::vector<std::string> optional_absent;
  std::vector<std::string> unknown_columns;
  std::string force_source;  ///< which columns the utilisation comes from
  std::vector<SegmentSummary> segments;
};

DatasetSummary Summarize(const Dataset& ds);
std::string SummaryToText(const DatasetSummary& s);
nlohmann::ordered_json SummaryToJson(const DatasetSummary& s);

}  // namespace mubench
