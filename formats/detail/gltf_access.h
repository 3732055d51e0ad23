// Checked access to an untrusted tinygltf model, shared by the glTF readers (gltf_read.cc,
// gltf_pose.cc): accessor values against their views and buffers, the node graph as a tree
// without cycles, node transforms with finite numbers, skins' joint lists. Every failure is an
// InputError "file: expected X, found Y". Internal to formats/.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

namespace tinygltf {
class Model;
struct Accessor;
}

namespace kine::formats::detail {

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, std::string path) : m_(model), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& path() const { return path_; }
  const tinygltf::Model& model() const { return m_; }

  // Values of an accessor as floats, `components` per element (normalised integers are
  // converted as the spec says); checked against its view and buffer, every value finite.
  std::vector<float> floats(int accessor, int components, const std::string& what) const;
  // Values of an accessor of unsigned integers (unsigned byte, short or int, not normalised),
  // `components` per element: indices, JOINTS_n.
  std::vector<std::uint32_t> unsignedInts(int accessor, int components, const std::string& what) const;
  // Components per element of an accessor (SCALAR 1 ... MAT4 16), its index checked.
  int componentsOf(int accessor, const std::string& what) const;

 private:
  void checkIndex(int accessor, const std::string& what) const;
  // The accessor, checked in range, dense and of `components` per element; `name` is set to
  // how messages call it ("what (accessor N)").
  const tinygltf::Accessor& denseAccessor(int accessor, int components, const std::string& what, std::string& name) const;
  // The first byte of element 0 and the stride, everything checked; null when count is 0 or
  // the accessor has no view (all zeros).
  const unsigned char* elements(int accessor, int components, int size, const std::string& name, std::uint64_t& stride) const;

  const tinygltf::Model& m_;
  std::string path_;
};

// The node graph checked as a tree (child indices in range, one parent at most, no cycles),
// with every node's static local transform (matrix or TRS, finite numbers).
struct NodeTree {
  std::vector<int> parent;               // -1 for a root
  std::vector<int> depth;                // 0 for a root
  std::vector<int> by_depth;             // node indices, parents before children
  std::vector<glm::dmat4> static_local;  // the node's own transform

  int nodeCount() const { return static_cast<int>(parent.size()); }
  // World matrices from one local matrix per node (no allocation once `world` is sized).
  void worlds(const std::vector<glm::dmat4>& local, std::vector<glm::dmat4>& world) const;
};
NodeTree checkedNodeTree(const GltfReader& reader);

// Every skin's joints: at least one, node indices in range, each once.
void checkSkins(const GltfReader& reader);

}  // namespace kine::formats::detail
