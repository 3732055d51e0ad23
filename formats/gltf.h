// glTF 2.0 output (via tinygltf): the skeleton as nodes with a skin and inverse bind
// matrices, a rigidly skinned body mesh made from the body boxes (what collides is what
// you see), the scene objects (wall, door on its hinge, knob) as meshes, and one animation
// with joint rotations, the root translation and the door's swing. Written for the Khronos
// validator's 0 errors, 0 warnings: min/max from the float32 values written, 4-byte aligned
// views, no byteStride or target on animation and inverse-bind views, unit quaternions whose
// sign stays continuous from key to key. glTF's axes and units are ours (+Y up, metres).
#pragma once

#include <string>

#include "formats/input_error.h"
#include "kine/motion_clip.h"
#include "kine/scene.h"
#include "kine/skeleton.h"

namespace kine::formats {

struct GltfWriteOptions {
  bool binary = false;          // .glb (one file) instead of .gltf + .bin
  std::string generator = "kine";
};

// Writes `path` (and, for .gltf, `path` with its extension replaced by .bin) atomically.
// `scene` may be null (skeleton and body only); its hinge angles come from the clip's tracks.
// Throws std::invalid_argument for an invalid clip, std::runtime_error when writing fails.
void writeGltf(const Skeleton& skeleton, const MotionClip& clip, const Scene* scene, const std::string& path,
               const GltfWriteOptions& options = {});

// The bytes writeGltf would write: the JSON (or GLB) and, for .gltf, the .bin contents.
struct GltfBytes {
  std::string main;
  std::string bin;      // empty for GLB
  std::string bin_name; // the .bin's file name, referenced from the JSON
};
GltfBytes gltfBytes(const Skeleton& skeleton, const MotionClip& clip, const Scene* scene, const std::string& file_name,
                    const GltfWriteOptions& options = {});

// A skinned skeleton and its animation read back (for inspect and retargeting): the skin's
// joints, parent before child, the rest (bind) pose from the inverse bind matrices, and the
// first animation sampled at its key times (linear, slerp). Throws InputError naming the
// file and what is missing ("expected a skin with joints, found none").
struct GltfAnimation {
  Skeleton skeleton;
  MotionClip clip;
  bool animated = false;  // false: the file has no animation; the clip is the node pose
};
GltfAnimation readGltf(const std::string& path);

}  // namespace kine::formats
