// A user's glTF character copied into another model, as the crowd writer puts it: the file's
// data once (accessors and their bytes, materials, textures, samplers and images, every image
// embedded once in buffer 0), then as many copies of its nodes as the crowd has members of it,
// each with its own mesh objects and skins over the shared data. Cameras, lights and the
// file's own animations stay out. Internal to formats (tinygltf is only declared here).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "formats/gltf.h"
#include "kine/motion_clip.h"

namespace tinygltf {
class Model;
}

namespace kine::formats::detail {

class GltfPacker;
struct GltfNodeKeys;

class GltfRigCopier {
 public:
  // Loads `file` (InputError naming it when it does not load) and appends its data to `into`.
  GltfRigCopier(tinygltf::Model& into, GltfPacker& pack, const std::string& file);
  ~GltfRigCopier();
  GltfRigCopier(GltfRigCopier&&) noexcept;

  // A copy of the nodes of the file's scene under `parent` (a node of `into`; its skinned mesh
  // nodes at the roots of `into`'s scene `scene`), every name followed by `suffix`; returns
  // the new index of each of the file's nodes (-1: not copied).
  std::vector<int> addCopy(int scene, int parent, const std::string& suffix);

  // The channel values that drive the character's joint nodes with `clip` (a motion of
  // rig.skeleton), in the file's node indices (detail::characterNodeKeys).
  std::vector<GltfNodeKeys> keys(const GltfAnimation& rig, const MotionClip& clip) const;

  // What the file's data took in `into`'s buffer, and its images.
  std::size_t images() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kine::formats::detail
