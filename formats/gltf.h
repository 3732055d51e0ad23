// glTF 2.0 output (via tinygltf): the skeleton as nodes with a skin and inverse bind
// matrices, a rigidly skinned body mesh made from the body boxes (what collides is what
// you see), the scene objects (wall, door on its hinge, knob) as meshes, and one animation
// with joint rotations, the root translation and the door's swing. Written for the Khronos
// validator's 0 errors, 0 warnings: min/max from the float32 values written, 4-byte aligned
// views, no byteStride or target on animation and inverse-bind views, unit quaternions whose
// sign stays continuous from key to key. glTF's axes and units are ours (+Y up, metres).
#pragma once

#include <string>
#include <vector>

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

// A skinned skeleton and its animation read back (for inspect, retargeting and learning on a
// character), as three.js and Blender place it: every ancestor node's transform counts (matrix
// or TRS, any depth; Blender's armature node with its -90 degree X rotation and 0.01 scale,
// FBX2glTF's 100x scale), so joint world positions are the file's. Scales are folded into the
// offsets (the skeleton is rigid). The rest is the skin's bind pose, each joint's world the
// inverse of its inverse bind matrix (glTF's skinning: the skinned mesh node's transform is
// ignored, so the mesh stands in that pose where its vertices say), else the nodes' own pose. The animation is sampled at even
// times from its keys (LINEAR, STEP and CUBICSPLINE samplers; translation, rotation and scale
// channels on any node, joint or not); joints whose translation moves get translation tracks.
// Every index, count, offset and length in the file is checked before use; node graphs with a
// cycle or a node with two parents are refused; external URIs must stay inside the file's
// folder. Throws InputError "file: expected X, found Y".
struct GltfReadOptions {
  int skin = -1;       // -1: the first skin whose joints have the body roles, else skin 0
  int animation = 0;   // which animation to sample
  std::string animation_name;  // non-empty: the first animation with this name (else `animation`);
                               // a name the file lacks is an InputError listing those it has
};

struct GltfAnimation {
  Skeleton skeleton;   // the skin's joints (and, when it has several roots, their common parent)
  MotionClip clip;
  bool animated = false;   // false: the file has no animation; the clip is the node pose
  int skin = 0;            // the skin read
  int skins = 0;           // skins in the file
  std::string skin_note;   // why this skin was chosen, when the file has several
  std::string pose_note;   // the joints' node pose stands apart from the skin's bind pose (what is measured), when it does
  double start_time = 0.0; // the animation's first key (s): the clip's frame 0 is that time
  std::string time_note;   // said when start_time is not 0 (Blender's exporter starts at frame 1, 1/24 s)
  std::vector<int> joint_nodes;  // the node index of each joint (-1 for a synthetic root)
};
GltfAnimation readGltf(const std::string& path, const GltfReadOptions& options = {});

// The animations a glTF holds, in order: name, channel count, and the last key time.
struct GltfAnimationInfo {
  std::string name;
  int channels = 0;
  float duration_s = 0.0f;
};
std::vector<GltfAnimationInfo> listGltfAnimations(const std::string& path);

// "image/png" or "image/jpeg" when `bytes` start with that format's signature and decode
// whole (at most 8192 x 8192 pixels); empty otherwise. The image types a glTF may embed.
std::string decodableImageType(const std::string& bytes);

}  // namespace kine::formats
