// Writing a motion onto the user's own character: their glTF or GLB is loaded with tinygltf,
// one animation is added (or one replaced) that drives the character's own joint nodes in
// their own local space, and the file is written back whole: nodes and their transforms,
// meshes, skins, materials, textures and images (their encoded bytes as they were), cameras,
// lights, extensions, extras and the other animations stay as they were.
#pragma once

#include <string>
#include <vector>

#include "formats/atomic_file.h"
#include "formats/gltf.h"
#include "kine/motion_clip.h"
#include "kine/scene.h"

namespace kine::formats {

struct CharacterAnimationOptions {
  std::string name;      // the new animation's name; not empty
  bool replace = false;  // replace the animation called `name` (which must exist), in its place
  // Also add the door scene (wall, door, knob as meshes, the door's swing from the clip's hinge
  // tracks in the new animation), at the place the action had it in the world: the clip's
  // world is the file's, so a hand kept on the knob by retargeting meets it there.
  const Scene* scene = nullptr;
  // Metres per unit of the character's world: `rig` and `clip` are in metres, the file keeps
  // its own units (a converter's centimetres: 0.01). A scene is refused unless it is 1.
  double metres_per_unit = 1.0;
};

// The files writeCharacterAnimation writes, main file first: `out_path` (a GLB, or the .gltf's
// JSON), for a .gltf whose buffer 0 is not a data URI the new buffer beside it (OUT.bin), and
// when `out_path` is in another folder than the character, copies of the other files the
// character names (buffers, images) at the same relative paths.
std::vector<FileContents> characterAnimationFiles(const std::string& character_path, const GltfAnimation& rig, const MotionClip& clip,
                                                  const std::string& out_path, const CharacterAnimationOptions& options);

// `rig` is what readGltf returned for `character_path` (its skeleton, joint_nodes), `clip` a
// motion of rig.skeleton (kine's world: the file's world, metres, +Y up). For joint k on node
// n, the node's world at time t becomes rigid_k(t) * S_n, with rigid_k(t) the clip's world
// transform of joint k and S_n = inverse(rigid(W_n)) * W_n the non-rigid rest of the node's
// world W_n in the file (a Blender armature's 0.01 scale); the channel values are that world
// brought into the node's parent at t. Every joint node gets a rotation channel; translation
// where the joint is the root, has a translation track, or moves off the node's translation;
// scale only where it leaves the node's scale. Keys at every frame from time 0, LINEAR, unit
// quaternions with a continuous sign, min/max of the times from the float32 values written.
// The output's extension is its container: a .glb holds buffer 0 in its BIN chunk, a .gltf
// keeps data URIs as they were and writes buffer 0 as OUT.bin when it was a file or a BIN
// chunk; images stay where they were (a buffer view, a data URI, a file), except that a data
// URI image goes into a buffer view of a GLB.
// Throws InputError for a character that does not fit (an animation name that exists without
// `replace`, or is missing with it; a joint node given by a matrix, which no channel can
// drive), std::invalid_argument for a clip that is not of rig.skeleton or an output that is
// neither .glb nor .gltf, OutputError when writing fails. Nothing is written on any error.
void writeCharacterAnimation(const std::string& character_path, const GltfAnimation& rig, const MotionClip& clip,
                             const std::string& out_path, const CharacterAnimationOptions& options);

}  // namespace kine::formats
