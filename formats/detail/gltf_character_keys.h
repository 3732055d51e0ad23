// The channel values that drive a user's glTF character's own joint nodes with a motion of its
// skeleton (formats/gltf_character.h gives the rule: each node's world becomes the joint's
// world times the node's non-rigid rest, brought into its parent). The character writer adds
// them to the file as one animation; the crowd writer (formats/crowd_gltf.h) writes them once
// per variant for every copy of the character. Internal to formats.
#pragma once

#include <string>
#include <vector>

#include "formats/gltf.h"
#include "kine/motion_clip.h"

namespace tinygltf {
class Model;
}

namespace kine::formats::detail {

// One joint node's keys, one per frame of the clip: rotations (xyzw, unit, sign continuous),
// translations and scales (xyz). `moves`: the translation needs a channel (the root, a joint
// with a translation track, or one that moves off the node's translation); `scales`: the
// scale leaves the node's.
struct GltfNodeKeys {
  int node = -1;
  bool moves = false, scales = false;
  std::vector<float> rotation, translation, scale;
};

// In joint order (root first); joints without a node (a synthetic root) have none. The clip is
// in metres; the keys are in the file's units, `metres_per_unit` metres each. Throws
// InputError naming `character` for a node tree with a cycle or a joint node given by a matrix,
// std::invalid_argument for joint nodes out of range.
std::vector<GltfNodeKeys> characterNodeKeys(const tinygltf::Model& m, const std::string& character, const GltfAnimation& rig, const MotionClip& clip,
                                            double metres_per_unit = 1.0);

}  // namespace kine::formats::detail
