// Appending data and channels to a tinygltf model the way every kine glTF writer must (kine's
// own export, the door scene, the character writer): buffer 0 only, each view 4-byte aligned,
// no byteStride, min/max from the float32 values actually written (the validator compares
// exactly). Internal to formats (tinygltf is only declared here).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
struct Animation;
}  // namespace tinygltf

namespace kine::formats::detail {

class GltfPacker {
 public:
  // Gives the model a buffer 0 when it has none; keeps the buffers it has.
  explicit GltfPacker(tinygltf::Model& m);

  // A view of `bytes` bytes at the end of buffer 0; `target` 0 for none (animation data).
  int view(const void* data, std::size_t bytes, int target);
  // Float data with `components` per element (accessor `type`), min/max when asked.
  int floats(const std::vector<float>& values, int components, int type, int target, bool min_max);
  // Integer data of `component_type` (bytes per component `component_bytes`).
  int integers(const void* data, std::size_t count, std::size_t components, int component_bytes, int component_type, int type, int target);

 private:
  tinygltf::Model& m_;
};

// A LINEAR sampler from `input` (times) to `output` (values) and the channel driving `node`'s
// `path` ("translation", "rotation", "scale") with it.
void addLinearChannel(tinygltf::Animation& anim, int input, int output, int node, const std::string& path);

}  // namespace kine::formats::detail
