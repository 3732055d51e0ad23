// Reading the files the commands take as a rig: a BVH (its shape kept, to write it back) or
// a glTF skin, and telling files apart by their extension.
#pragma once

#include <optional>
#include <string>

#include "formats/bvh.h"
#include "kine/motion_clip.h"
#include "kine/skeleton.h"

namespace kine::cli {

bool endsWith(const std::string& s, const std::string& suffix);

struct Rig {
  Skeleton skeleton;
  MotionClip clip;
  std::optional<formats::BvhFile> bvh;  // the shape to write back, for a BVH rig
  double metres_per_unit = 1.0;
  bool animated = true;
};

// .bvh (centimetres), .gltf or .glb; throws formats::InputError for a malformed file and
// std::invalid_argument for another extension. `want_motion`: a glTF without an animation
// is an error.
Rig loadRig(const std::string& path, bool want_motion);

}  // namespace kine::cli
