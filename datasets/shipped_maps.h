#pragma once
// The maps of maps/*.yaml, embedded into the library at configure time by
// maps/CMakeLists.txt (the generated shipped_maps_data.cc defines the table),
// so that `mubench import --map carmaker` works from the build folder, after
// an install, and from any working folder.
#include <utility>
#include <vector>

namespace mubench {

/// (name, YAML text) of every shipped map, sorted by name.
const std::vector<std::pair<const char*, const char*>>& ShippedMapTable();

}  // namespace mubench
