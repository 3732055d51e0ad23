#include "formats/detail/gltf_access.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_set>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/detail/gltf_model.h"
#include "formats/input_error.h"

namespace kine::formats::detail {

void GltfReader::fail(const std::string& what) const { throw InputError(path_ + ": " + what); }

void GltfReader::checkIndex(int accessor, const std::string& what) const {
  if (accessor < 0 || accessor >= static_cast<int>(m_.accessors.size())) {
    fail("expected an accessor index for " + what + " below " + std::to_string(m_.accessors.size()) + ", found " + std::to_string(accessor));
  }
}

int GltfReader::componentsOf(int accessor, const std::string& what) const {
  checkIndex(accessor, what);
  return tinygltf::GetNumComponentsInType(static_cast<uint32_t>(m_.accessors[accessor].type));
}

const unsigned char* GltfReader::elements(int accessor, int components, int size, const std::string& name, std::uint64_t& stride) const {
  const tinygltf::Accessor& a = m_.accessors[accessor];
  const std::uint64_t count = a.count;
  const std::uint64_t element = static_cast<std::uint64_t>(components) * size;
  if (count > (std::uint64_t{1} << 31) / static_cast<std::uint64_t>(components)) fail("expected a count that fits for " + name + ", found " + std::to_string(count));
  // No view: all zeros (glTF 2.0, 3.6.2.3). Such an accessor costs its count in memory while
  // its file costs nothing: a few million elements are plenty for any real use of one.
  if (a.bufferView < 0 && count * components > (std::uint64_t{1} << 24)) {
    fail("expected an accessor without data (all zeros) of at most " + std::to_string((std::uint64_t{1} << 24) / components) + " elements for " + name +
         ", found " + std::to_string(count));
  }
  if (count == 0 || a.bufferView < 0) return nullptr;
  if (a.bufferView >= static_cast<int>(m_.bufferViews.size())) {
    fail("expected a buffer view index below " + std::to_string(m_.bufferViews.size()) + " for " + name + ", found " + std::to_string(a.bufferView));
  }
  const tinygltf::BufferView& v = m_.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m_.buffers.size())) {
    fail("expected a buffer index below " + std::to_string(m_.buffers.size()) + " in buffer view " + std::to_string(a.bufferView) + ", found " + std::to_string(v.buffer));
  }
  const std::vector<unsigned char>& b = m_.buffers[v.buffer].data;
  stride = v.byteStride ? v.byteStride : element;
  if (stride < element || stride > 252 || stride % size) {
    fail("expected a byte stride of at least " + std::to_string(element) + " (at most 252, a multiple of " + std::to_string(size) +
         ") in buffer view " + std::to_string(a.bufferView) + ", found " + std::to_string(stride));
  }
  const std::uint64_t viewEnd = static_cast<std::uint64_t>(v.byteOffset) + v.byteLength;
  if (v.byteOffset > b.size() || v.byteLength > b.size() || viewEnd > b.size()) {
    fail("expected buffer view " + std::to_string(a.bufferView) + " (bytes " + std::to_string(v.byteOffset) + " to " + std::to_string(viewEnd) +
         ") inside its buffer of " + std::to_string(b.size()) + " bytes, found it past the end");
  }
  const std::uint64_t need = static_cast<std::uint64_t>(a.byteOffset) + (count - 1) * stride + element;
  if (a.byteOffset > v.byteLength || need > v.byteLength) {
    fail("expected " + name + " (" + std::to_string(count) + " elements from byte " + std::to_string(a.byteOffset) + ") inside buffer view " +
         std::to_string(a.bufferView) + " of " + std::to_string(v.byteLength) + " bytes, found it needs " + std::to_string(need));
  }
  return b.data() + v.byteOffset + a.byteOffset;
}

const tinygltf::Accessor& GltfReader::denseAccessor(int accessor, int components, const std::string& what, std::string& name) const {
  checkIndex(accessor, what);
  const tinygltf::Accessor& a = m_.accessors[accessor];
  name = what + " (accessor " + std::to_string(accessor) + ")";
  if (a.sparse.isSparse) fail("expected a dense accessor for " + name + ", found a sparse one");
  const int have = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (have != components) fail("expected " + std::to_string(components) + " components per element for " + name + ", found " + std::to_string(have));
  return a;
}

std::vector<float> GltfReader::floats(int accessor, int components, const std::string& what) const {
  std::string name;
  const tinygltf::Accessor& a = denseAccessor(accessor, components, what, name);
  int size = 0;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: size = 4; break;
    case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = a.normalized ? 1 : 0; break;
    case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = a.normalized ? 2 : 0; break;
    default: size = 0;
  }
  if (size == 0) fail("expected float or normalised integer data for " + name + ", found component type " + std::to_string(a.componentType));
  std::uint64_t stride = 0;
  const unsigned char* base = elements(accessor, components, size, name, stride);
  const std::uint64_t count = a.count;
  std::vector<float> out(static_cast<std::size_t>(count * components), 0.0f);
  if (!base) return out;
  for (std::uint64_t i = 0; i < count; ++i) {
    const unsigned char* e = base + i * stride;
    for (int c = 0; c < components; ++c) {
      float x = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&x, e + 4 * c, 4); break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: x = std::max(static_cast<float>(static_cast<signed char>(e[c])) / 127.0f, -1.0f); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = static_cast<float>(e[c]) / 255.0f; break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          std::int16_t s;
          std::memcpy(&s, e + 2 * c, 2);
          x = std::max(static_cast<float>(s) / 32767.0f, -1.0f);
          break;
        }
        default: {
          std::uint16_t s;
          std::memcpy(&s, e + 2 * c, 2);
          x = static_cast<float>(s) / 65535.0f;
        }
      }
      if (!std::isfinite(x)) fail("expected finite values in " + name + ", found " + std::to_string(x) + " at element " + std::to_string(i));
      out[static_cast<std::size_t>(i * components + c)] = x;
    }
  }
  return out;
}

std::vector<std::uint32_t> GltfReader::unsignedInts(int accessor, int components, const std::string& what) const {
  std::string name;
  const tinygltf::Accessor& a = denseAccessor(accessor, components, what, name);
  int size = 0;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: size = 4; break;
    default: size = 0;
  }
  if (size == 0 || a.normalized) {
    fail("expected unsigned byte, short or int data, not normalised, for " + name + ", found component type " + std::to_string(a.componentType) +
         (a.normalized ? " normalised" : ""));
  }
  std::uint64_t stride = 0;
  const unsigned char* base = elements(accessor, components, size, name, stride);
  const std::uint64_t count = a.count;
  std::vector<std::uint32_t> out(static_cast<std::size_t>(count * components), 0);
  if (!base) return out;
  for (std::uint64_t i = 0; i < count; ++i) {
    const unsigned char* e = base + i * stride;
    for (int c = 0; c < components; ++c) {
      std::uint32_t x = 0;
      if (size == 1) {
        x = e[c];
      } else if (size == 2) {
        std::uint16_t s;
        std::memcpy(&s, e + 2 * c, 2);
        x = s;
      } else {
        std::memcpy(&x, e + 4 * c, 4);
      }
      out[static_cast<std::size_t>(i * components + c)] = x;
    }
  }
  return out;
}

namespace {

// A node's static local transform, TRS or matrix, in double; values checked finite.
glm::dmat4 localMatrix(const GltfReader& r, const tinygltf::Node& n, int index) {
  auto finite = [&](const std::vector<double>& v, std::size_t size, const char* what) {
    if (!v.empty() && v.size() != size) r.fail("expected node " + std::to_string(index) + "'s " + what + " to have " + std::to_string(size) + " numbers, found " + std::to_string(v.size()));
    for (double x : v) {
      if (!std::isfinite(x) || std::fabs(x) > 1e12) r.fail("expected finite numbers in node " + std::to_string(index) + "'s " + what + ", found " + std::to_string(x));
    }
  };
  finite(n.matrix, 16, "matrix");
  finite(n.translation, 3, "translation");
  finite(n.rotation, 4, "rotation");
  finite(n.scale, 3, "scale");
  return nodeMatrix(n);
}

}  // namespace

NodeTree checkedNodeTree(const GltfReader& r) {
  const tinygltf::Model& m = r.model();
  const int nodeCount = static_cast<int>(m.nodes.size());
  NodeTree tree;
  tree.parent.assign(nodeCount, -1);
  for (int n = 0; n < nodeCount; ++n) {
    for (int c : m.nodes[n].children) {
      if (c < 0 || c >= nodeCount) r.fail("expected child indices below " + std::to_string(nodeCount) + " in node " + std::to_string(n) + ", found " + std::to_string(c));
      if (c == n) r.fail("expected a node tree, found node " + std::to_string(n) + " its own child");
      if (tree.parent[c] >= 0) r.fail("expected a node tree, found node " + std::to_string(c) + " a child of both node " + std::to_string(tree.parent[c]) + " and node " + std::to_string(n));
      tree.parent[c] = n;
    }
  }
  tree.depth.assign(nodeCount, -1);
  std::vector<int> chain;
  for (int n = 0; n < nodeCount; ++n) {
    chain.clear();
    int p = n;
    while (p >= 0 && tree.depth[p] < 0) {
      if (static_cast<int>(chain.size()) > nodeCount) r.fail("expected a node tree, found a cycle through node " + std::to_string(n));
      chain.push_back(p);
      p = tree.parent[p];
    }
    int d = p < 0 ? -1 : tree.depth[p];
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) tree.depth[*it] = ++d;
  }
  tree.static_local.resize(nodeCount);
  for (int n = 0; n < nodeCount; ++n) tree.static_local[n] = localMatrix(r, m.nodes[n], n);
  tree.by_depth.resize(nodeCount);
  for (int n = 0; n < nodeCount; ++n) tree.by_depth[n] = n;
  std::stable_sort(tree.by_depth.begin(), tree.by_depth.end(), [&](int a, int b) { return tree.depth[a] < tree.depth[b]; });
  return tree;
}

void NodeTree::worlds(const std::vector<glm::dmat4>& local, std::vector<glm::dmat4>& world) const {
  world.resize(parent.size());
  for (int n : by_depth) world[n] = parent[n] < 0 ? local[n] : world[parent[n]] * local[n];
}

void checkSkins(const GltfReader& r) {
  const tinygltf::Model& m = r.model();
  const int nodeCount = static_cast<int>(m.nodes.size());
  for (std::size_t k = 0; k < m.skins.size(); ++k) {
    const tinygltf::Skin& sk = m.skins[k];
    if (sk.joints.empty()) r.fail("expected joints in skin " + std::to_string(k) + ", found none");
    std::unordered_set<int> seen;
    for (int j : sk.joints) {
      if (j < 0 || j >= nodeCount) r.fail("expected joint node indices below " + std::to_string(nodeCount) + " in skin " + std::to_string(k) + ", found " + std::to_string(j));
      if (!seen.insert(j).second) r.fail("expected each joint once in skin " + std::to_string(k) + ", found node " + std::to_string(j) + " twice");
    }
  }
}

}  // namespace kine::formats::detail
