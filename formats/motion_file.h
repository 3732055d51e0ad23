// Reading a motion file from C++ as the kine commands read it: a BVH, a glTF/GLB or a learned
// action.json into one clip with its skeleton (metres, +Y up) and its joint roles. Every reader
// throws formats::InputError naming the file and what was expected ("walk.bvh:12:5: expected
// a joint name, found '}'"), as the CLI says it (exit 2).
#pragma once

#include <string>
#include <vector>

#include "formats/bvh.h"
#include "formats/gltf.h"
#include "kine/motion_clip.h"
#include "kine/rig/roles.h"
#include "kine/skeleton.h"

namespace kine::formats {

// A BVH file: parseBvh, then toAnimation (units guessed from a human height unless `options`
// set them). `file`, when given, gets the file as parsed (its shape, to write it back).
BvhAnimation readBvh(const std::string& path, const BvhReadOptions& options = {}, BvhFile* file = nullptr);

// A glTF rig's unit: glTF's metres, unless the rig (rigSize) is no human height in metres and a
// standard unit makes it one (a converter from FBX leaves a character 170 units tall: cm).
struct GltfUnitsGuess {
  double metres_per_unit = 1.0;
  std::string name;        // "cm", ...; empty: metres
  double size_units = 0.0;  // the rig's size in the file's units
};
GltfUnitsGuess guessGltfUnits(const Skeleton& skeleton);

struct MotionFile {
  Skeleton skeleton;  // metres, +Y up
  MotionClip clip;    // frame 0 is start_time_s in the file
  RoleMap roles;      // mapRoles(skeleton)
  double metres_per_unit = 1.0;  // the file's unit
  double start_time_s = 0.0;     // glTF: the animation's first key
  std::vector<std::string> notes;  // what was guessed or changed (units, a Z-up rest turned, the skin chosen)
};

// By extension: .bvh (readBvh; a rest standing along Z turned to +Y up), .gltf or .glb
// (readGltf, its first animation; in a converter's centimetres when guessGltfUnits says so) or
// .json (a kine action.json, baked as kine learn bakes it, 30 fps). Anything else is an
// InputError.
MotionFile readMotion(const std::string& path);

}  // namespace kine::formats
