// A crowd as one glTF 2.0 scene: each character as kine export writes one (its joints as
// nodes, a skin, its body boxes as a rigidly skinned mesh, its door scene) under a node of its
// own that carries its place, and all their channels in one animation ("crowd") on one
// timeline: each character holds its first pose until its offset and its last pose after its
// action ends. Each variant's keys, each character's mesh data and each box size's mesh are
// written once and shared (formats/crowd.h).
// A member with a rig (CrowdMember::rig) is the user's character instead: its file's meshes,
// skins, materials and textures written once per character, its nodes copied per member (names
// followed by "_NN"), its joint nodes driven as kine retarget drives them
// (formats/gltf_character.h). Names are unique in the file (each character's root renamed), so
// readers that bind by name (Assimp, Blender) keep the characters apart. Written for the
// Khronos validator's 0 errors.
#pragma once

#include <string>
#include <vector>

#include "formats/crowd.h"
#include "formats/gltf.h"

namespace kine::formats {

// Whether the glTF character in `file` has a mesh in its scene to show (a rig of bones alone
// has none, and kine crowd shows it as the Biped its job learned on). InputError naming the
// file when it does not load.
bool gltfCharacterHasMesh(const std::string& file);

// The bytes (GLB, or .gltf JSON and its .bin) and the atomic write, as gltfBytes/writeGltf.
// Throws std::invalid_argument for a crowd checkCrowd refuses or a character over 255 joints.
GltfBytes crowdGltfBytes(const std::vector<CrowdMember>& crowd, const std::string& file_name, const GltfWriteOptions& options = {});
void writeCrowdGltf(const std::vector<CrowdMember>& crowd, const std::string& path, const GltfWriteOptions& options = {});

}  // namespace kine::formats
