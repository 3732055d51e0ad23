// The skeleton as JSON, the `kine skeleton --json` contract:
// {"height": m, "joints": [{"name", "parent": index or -1, "offset": [x,y,z] metres from the
// parent, "dofs": [{"name", "axis": [x,y,z], "min_degrees", "max_degrees"}],
// "box": {"center": [x,y,z], "axes": [[x,y,z] x3 columns], "half_extents": [x,y,z]} or null}]}
#pragma once

#include <nlohmann/json.hpp>

#include "kine/skeleton.h"

namespace kine::formats {

nlohmann::ordered_json skeletonToJson(const Skeleton& skeleton, float height);

}  // namespace kine::formats
