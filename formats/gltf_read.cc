// Reading a glTF 2.0 skin and one animation as a kine skeleton and motion clip, placed as
// three.js and Blender place it (see gltf.h). The file is untrusted: every index, count,
// offset and length is checked against what it points into before it is used.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <tuple>
#include <stdexcept>
#include <unordered_set>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/detail/gltf_model.h"
#include "formats/detail/json_text.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "kine/roles.h"

namespace kine::formats {

namespace {

class Reader {
 public:
  Reader(const tinygltf::Model& m, std::string path) : m_(m), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + what); }
  const std::string& path() const { return path_; }

  // Values of an accessor as floats, `components` per element (normalised integers are
  // converted as the spec says); checked against its view and buffer.
  std::vector<float> floats(int accessor, int components, const std::string& what) const {
    if (accessor < 0 || accessor >= static_cast<int>(m_.accessors.size())) {
      fail("expected an accessor index for " + what + " below " + std::to_string(m_.accessors.size()) + ", found " + std::to_string(accessor));
    }
    const tinygltf::Accessor& a = m_.accessors[accessor];
    const std::string name = what + " (accessor " + std::to_string(accessor) + ")";
    if (a.sparse.isSparse) fail("expected a dense accessor for " + name + ", found a sparse one");
    const int have = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    if (have != components) fail("expected " + std::to_string(components) + " components per element for " + name + ", found " + std::to_string(have));
    int size = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: size = 4; break;
      case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = a.normalized ? 1 : 0; break;
      case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = a.normalized ? 2 : 0; break;
      default: size = 0;
    }
    if (size == 0) fail("expected float or normalised integer data for " + name + ", found component type " + std::to_string(a.componentType));
    const std::uint64_t count = a.count;
    const std::uint64_t element = static_cast<std::uint64_t>(components) * size;
    if (count > (std::uint64_t{1} << 31) / static_cast<std::uint64_t>(components)) fail("expected a count that fits for " + name + ", found " + std::to_string(count));
    std::vector<float> out(static_cast<std::size_t>(count * components), 0.0f);
    if (count == 0 || a.bufferView < 0) return out;  // no view: all zeros (glTF 2.0, 3.6.2.3)
    if (a.bufferView >= static_cast<int>(m_.bufferViews.size())) {
      fail("expected a buffer view index below " + std::to_string(m_.bufferViews.size()) + " for " + name + ", found " + std::to_string(a.bufferView));
    }
    const tinygltf::BufferView& v = m_.bufferViews[a.bufferView];
    if (v.buffer < 0 || v.buffer >= static_cast<int>(m_.buffers.size())) {
      fail("expected a buffer index below " + std::to_string(m_.buffers.size()) + " in buffer view " + std::to_string(a.bufferView) + ", found " + std::to_string(v.buffer));
    }
    const std::vector<unsigned char>& b = m_.buffers[v.buffer].data;
    const std::uint64_t stride = v.byteStride ? v.byteStride : element;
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
    const unsigned char* base = b.data() + v.byteOffset + a.byteOffset;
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

 private:
  const tinygltf::Model& m_;
  std::string path_;
};

// A node's static local transform, TRS or matrix, in double; values checked finite.
glm::dmat4 localMatrix(const Reader& r, const tinygltf::Node& n, int index) {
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
  return detail::nodeMatrix(n);
}

// The rigid part of a world matrix: its translation and the rotation nearest its 3x3 part
// (columns normalised and made orthogonal; a scale is thereby folded out, and positions,
// which the translation carries exactly, are what a reader sees).
Transform rigid(const glm::dmat4& m) {
  const glm::dmat4 r = detail::rigidPart(m);
  return Transform{glm::normalize(glm::quat(glm::quat_cast(glm::dmat3(r)))), glm::vec3(m[3])};
}

struct Keyed {
  int node = -1;
  int path = 0;  // 0 translation, 1 rotation, 2 scale
  int interpolation = 0;  // 0 linear, 1 step, 2 cubic spline
  std::vector<float> times, values;
  int width = 3;
};

// A keyed channel's value at time t (clamped to its keys).
glm::dvec4 evaluate(const Keyed& k, double t) {
  const int w = k.width;
  const std::size_t n = k.times.size();
  const bool cubic = k.interpolation == 2;
  auto value = [&](std::size_t key) {
    const float* v = k.values.data() + (cubic ? (3 * key + 1) : key) * w;
    glm::dvec4 out(0.0);
    for (int c = 0; c < w; ++c) out[c] = v[c];
    return out;
  };
  // Compared in float, as the keys are: a double just below the last key can round onto it.
  const float tf = static_cast<float>(t);
  if (n == 1 || tf <= k.times.front()) return value(0);
  if (tf >= k.times.back()) return value(n - 1);
  const std::size_t found = static_cast<std::size_t>(std::upper_bound(k.times.begin(), k.times.end(), tf) - k.times.begin());
  const std::size_t hi = std::clamp<std::size_t>(found, 1, n - 1);
  const std::size_t lo = hi - 1;
  const double span = static_cast<double>(k.times[hi]) - k.times[lo];
  const double u = span > 0 ? std::clamp((t - k.times[lo]) / span, 0.0, 1.0) : 0.0;
  if (k.interpolation == 1) return value(lo);
  const glm::dvec4 a = value(lo), b = value(hi);
  if (cubic) {
    auto tangent = [&](std::size_t key, int which) {  // 0 in, 2 out
      const float* v = k.values.data() + (3 * key + which) * w;
      glm::dvec4 out(0.0);
      for (int c = 0; c < w; ++c) out[c] = v[c];
      return out;
    };
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * a + (u3 - 2 * u2 + u) * span * tangent(lo, 2) + (-2 * u3 + 3 * u2) * b + (u3 - u2) * span * tangent(hi, 0);
  }
  if (k.path == 1) {
    glm::dquat qa(a.w, a.x, a.y, a.z), qb(b.w, b.x, b.y, b.z);
    const glm::dquat q = glm::slerp(qa, qb, u);
    return glm::dvec4(q.x, q.y, q.z, q.w);
  }
  return a + (b - a) * u;
}

}  // namespace

GltfAnimation readGltf(const std::string& path, const GltfReadOptions& options) {
  tinygltf::Model m;
  detail::loadGltfModel(path, m);
  const Reader r(m, path);
  const int nodeCount = static_cast<int>(m.nodes.size());

  // The node graph: indices in range, one parent at most, no cycles.
  std::vector<int> parentNode(nodeCount, -1);
  for (int n = 0; n < nodeCount; ++n) {
    for (int c : m.nodes[n].children) {
      if (c < 0 || c >= nodeCount) r.fail("expected child indices below " + std::to_string(nodeCount) + " in node " + std::to_string(n) + ", found " + std::to_string(c));
      if (c == n) r.fail("expected a node tree, found node " + std::to_string(n) + " its own child");
      if (parentNode[c] >= 0) r.fail("expected a node tree, found node " + std::to_string(c) + " a child of both node " + std::to_string(parentNode[c]) + " and node " + std::to_string(n));
      parentNode[c] = n;
    }
  }
  std::vector<int> depth(nodeCount, -1);
  for (int n = 0; n < nodeCount; ++n) {
    std::vector<int> path_;
    int p = n;
    while (p >= 0 && depth[p] < 0) {
      if (static_cast<int>(path_.size()) > nodeCount) r.fail("expected a node tree, found a cycle through node " + std::to_string(n));
      path_.push_back(p);
      p = parentNode[p];
    }
    int d = p < 0 ? -1 : depth[p];
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) depth[*it] = ++d;
  }
  std::vector<glm::dmat4> staticLocal(nodeCount);
  for (int n = 0; n < nodeCount; ++n) staticLocal[n] = localMatrix(r, m.nodes[n], n);

  // Skins: indices checked; the one with the body roles, unless asked.
  const int skinCount = static_cast<int>(m.skins.size());
  if (skinCount == 0) r.fail("expected a skin with joints (a skinned skeleton), found none");
  for (int k = 0; k < skinCount; ++k) {
    const tinygltf::Skin& sk = m.skins[k];
    if (sk.joints.empty()) r.fail("expected joints in skin " + std::to_string(k) + ", found none");
    std::unordered_set<int> seen;
    for (int j : sk.joints) {
      if (j < 0 || j >= nodeCount) r.fail("expected joint node indices below " + std::to_string(nodeCount) + " in skin " + std::to_string(k) + ", found " + std::to_string(j));
      if (!seen.insert(j).second) r.fail("expected each joint once in skin " + std::to_string(k) + ", found node " + std::to_string(j) + " twice");
    }
  }
  if (options.skin >= skinCount || options.skin < -1) {
    r.fail("--skin: expected a skin index from 0 to " + std::to_string(skinCount - 1) + ", found " + std::to_string(options.skin));
  }

  // World matrices of nodes in depth order (parents first), for a given local per node.
  std::vector<int> byDepth(nodeCount);
  for (int n = 0; n < nodeCount; ++n) byDepth[n] = n;
  std::stable_sort(byDepth.begin(), byDepth.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  auto worlds = [&](const std::vector<glm::dmat4>& local, std::vector<glm::dmat4>& world) {
    world.resize(nodeCount);
    for (int n : byDepth) world[n] = parentNode[n] < 0 ? local[n] : world[parentNode[n]] * local[n];
  };
  std::vector<glm::dmat4> staticWorld;
  worlds(staticLocal, staticWorld);

  struct Built {
    Skeleton skeleton;
    std::vector<int> nodes;  // node of each joint, -1 for a synthetic root
  };
  auto buildSkin = [&](int k) {
    const tinygltf::Skin& sk = m.skins[k];
    std::vector<int> jointOfNode(nodeCount, -1);
    for (std::size_t i = 0; i < sk.joints.size(); ++i) jointOfNode[sk.joints[i]] = static_cast<int>(i);
    std::vector<int> roots;
    for (int node : sk.joints) {
      int p = parentNode[node];
      while (p >= 0 && jointOfNode[p] < 0) p = parentNode[p];
      if (p < 0) roots.push_back(node);
    }
    // Several root joints: their common ancestor node is the root (else a synthetic one).
    int rootNode = roots.front();
    bool synthetic = false;
    if (roots.size() > 1) {
      std::vector<int> chain;
      for (int p = parentNode[roots[0]]; p >= 0; p = parentNode[p]) chain.push_back(p);
      rootNode = -1;
      for (int c : chain) {
        bool common = true;
        for (int rt : roots) {
          bool under = false;
          for (int p = parentNode[rt]; p >= 0 && !under; p = parentNode[p]) under = p == c;
          common = common && under;
        }
        if (common) {
          rootNode = c;
          break;
        }
      }
      synthetic = rootNode < 0;
    }
    // Joints depth first from the root through the node children (a file we wrote reads back
    // in our joint order).
    std::vector<int> order;
    if (synthetic) {
      order.push_back(-1);
    } else if (jointOfNode[rootNode] < 0) {
      order.push_back(rootNode);
    }
    std::vector<int> stack;
    if (synthetic) {
      for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back(*it);
    } else {
      stack.push_back(rootNode);
    }
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      if (jointOfNode[node] >= 0) order.push_back(node);
      const std::vector<int>& kids = m.nodes[node].children;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
    }
    // Rest worlds: the bind pose (inverse bind matrices, placed by the skinned mesh's node, or
    // by the skeleton's parent node when no mesh uses the skin), else the node pose.
    std::vector<glm::dmat4> restWorld(order.size(), glm::dmat4(1.0));
    std::vector<float> ibm;
    if (sk.inverseBindMatrices >= 0) {
      ibm = r.floats(sk.inverseBindMatrices, 16, "the inverse bind matrices of skin " + std::to_string(k));
      if (ibm.size() < sk.joints.size() * 16) {
        r.fail("expected " + std::to_string(sk.joints.size()) + " inverse bind matrices in skin " + std::to_string(k) + ", found " +
               std::to_string(ibm.size() / 16));
      }
    }
    glm::dmat4 bindPlace(1.0);
    int meshNode = -1;
    for (int n = 0; n < nodeCount && meshNode < 0; ++n) {
      if (m.nodes[n].skin == k && m.nodes[n].mesh >= 0) meshNode = n;
    }
    if (meshNode >= 0) {
      bindPlace = staticWorld[meshNode];
    } else {
      int p = synthetic ? -1 : (jointOfNode[rootNode] >= 0 ? parentNode[rootNode] : rootNode);
      while (p >= 0 && jointOfNode[p] >= 0) p = parentNode[p];
      if (p >= 0) bindPlace = staticWorld[p];
    }
    for (std::size_t i = 0; i < order.size(); ++i) {
      const int node = order[i];
      if (node < 0) continue;
      restWorld[i] = staticWorld[node];
      const int j = jointOfNode[node];
      if (j >= 0 && !ibm.empty()) {
        const glm::dmat4 inv = glm::dmat4(glm::make_mat4(&ibm[static_cast<std::size_t>(j) * 16]));
        const double det = glm::determinant(inv);
        if (std::isfinite(det) && std::fabs(det) > 1e-18) restWorld[i] = bindPlace * glm::inverse(inv);
      }
    }
    std::vector<int> indexOfNode(nodeCount, -1);
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (order[i] >= 0) indexOfNode[order[i]] = static_cast<int>(i);
    }
    RawSkeleton raw;
    std::unordered_set<std::string> names;
    std::vector<Transform> rest(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) rest[i] = rigid(restWorld[i]);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const int node = order[i];
      RawJoint jt;
      std::string base = node < 0 ? "root" : m.nodes[node].name;
      if (base.empty()) base = "node" + std::to_string(node);
      jt.name = base;
      for (int dup = 2; !names.insert(jt.name).second; ++dup) jt.name = base + "_" + std::to_string(dup);
      int parent = -1;
      if (i > 0) {
        int p = node < 0 ? -1 : parentNode[node];
        while (p >= 0 && indexOfNode[p] < 0) p = parentNode[p];
        parent = p >= 0 ? indexOfNode[p] : 0;
      }
      jt.parent = parent;
      const Transform local = parent < 0 ? rest[i] : inverse(rest[parent]) * rest[i];
      jt.offset = local.translation;
      jt.rest_rotation = glm::normalize(local.rotation);
      raw.joints.push_back(jt);
    }
    try {
      return Built{buildSkeleton(raw), order};
    } catch (const std::invalid_argument& e) {
      r.fail(std::string("expected a skeleton in skin ") + std::to_string(k) + ", found " + e.what());
    }
  };

  GltfAnimation out;
  out.skins = skinCount;
  int chosen = options.skin;
  std::optional<Built> built;
  if (chosen < 0) {
    for (int k = 0; k < skinCount && chosen < 0; ++k) {
      Built b = buildSkin(k);
      try {
        requireBodyRoles(b.skeleton, mapRoles(b.skeleton));
        chosen = k;
        built = std::move(b);
      } catch (const std::invalid_argument&) {
        // Not a body: try the next skin.
      }
    }
    if (chosen >= 0 && skinCount > 1) {
      out.skin_note = "skin " + std::to_string(chosen) + " of " + std::to_string(skinCount) + " (\"" + m.skins[chosen].name +
                      "\"), the first with the body roles; --skin to choose";
    }
    if (chosen < 0) {
      chosen = 0;
      if (skinCount > 1) out.skin_note = "skin 0 of " + std::to_string(skinCount) + ": none has the body roles; --skin to choose";
    }
  }
  if (!built) built = buildSkin(chosen);
  out.skin = chosen;
  out.joint_nodes = built->nodes;
  out.skeleton = std::move(built->skeleton);
  const Skeleton& s = out.skeleton;
  const std::vector<int>& jointNodes = out.joint_nodes;

  // The animation: its channels on any node, checked; those on a joint or above one count.
  std::vector<Keyed> keyed;
  int animationIndex = options.animation;
  if (!options.animation_name.empty()) {
    animationIndex = -1;
    std::string names;
    for (std::size_t a = 0; a < m.animations.size(); ++a) {
      if (m.animations[a].name == options.animation_name && animationIndex < 0) animationIndex = static_cast<int>(a);
      names += (a ? ", '" : "'") + m.animations[a].name + "'";
    }
    if (animationIndex < 0) {
      r.fail("--animation: expected the name of one of its animations (" + (names.empty() ? std::string("it has none") : names) + "), found '" +
             options.animation_name + "'");
    }
  }
  if (!m.animations.empty()) {
    if (animationIndex < 0 || animationIndex >= static_cast<int>(m.animations.size())) {
      r.fail("--animation: expected an index from 0 to " + std::to_string(m.animations.size() - 1) + ", found " + std::to_string(animationIndex));
    }
    const tinygltf::Animation& anim = m.animations[animationIndex];
    std::vector<bool> relevant(nodeCount, false);
    for (int node : jointNodes) {
      for (int p = node; p >= 0; p = parentNode[p]) relevant[p] = true;
    }
    const std::string where = "animation " + std::to_string(animationIndex);
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = anim.channels[c];
      const std::string name = where + " channel " + std::to_string(c);
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size())) {
        r.fail("expected a sampler index below " + std::to_string(anim.samplers.size()) + " in " + name + ", found " + std::to_string(ch.sampler));
      }
      if (ch.target_node >= nodeCount) r.fail("expected a target node below " + std::to_string(nodeCount) + " in " + name + ", found " + std::to_string(ch.target_node));
      if (ch.target_node < 0) continue;  // targets something an extension defines
      int pathKind = -1;
      if (ch.target_path == "translation") pathKind = 0;
      else if (ch.target_path == "rotation") pathKind = 1;
      else if (ch.target_path == "scale") pathKind = 2;
      else if (ch.target_path == "weights") continue;
      else r.fail("expected a target path translation, rotation, scale or weights in " + name + ", found '" + ch.target_path + "'");
      if (!relevant[ch.target_node]) continue;
      if (m.nodes[ch.target_node].matrix.size() == 16) r.fail("expected an animated node without a matrix (glTF 2.0, 3.7.2.1), found node " + std::to_string(ch.target_node) + " with one");
      const tinygltf::AnimationSampler& sm = anim.samplers[ch.sampler];
      Keyed k;
      k.node = ch.target_node;
      k.path = pathKind;
      k.width = pathKind == 1 ? 4 : 3;
      if (sm.interpolation.empty() || sm.interpolation == "LINEAR") k.interpolation = 0;
      else if (sm.interpolation == "STEP") k.interpolation = 1;
      else if (sm.interpolation == "CUBICSPLINE") k.interpolation = 2;
      else r.fail("expected LINEAR, STEP or CUBICSPLINE in " + where + " sampler " + std::to_string(ch.sampler) + ", found '" + sm.interpolation + "'");
      k.times = r.floats(sm.input, 1, where + " sampler " + std::to_string(ch.sampler) + " times");
      k.values = r.floats(sm.output, k.width, where + " sampler " + std::to_string(ch.sampler) + " values");
      if (k.times.empty()) r.fail("expected at least one key time in " + where + " sampler " + std::to_string(ch.sampler) + ", found none");
      for (std::size_t t = 1; t < k.times.size(); ++t) {
        if (!(k.times[t] >= k.times[t - 1])) {
          r.fail("expected increasing key times in " + where + " sampler " + std::to_string(ch.sampler) + ", found " + std::to_string(k.times[t]) +
                 " after " + std::to_string(k.times[t - 1]));
        }
      }
      const std::size_t wanted = k.times.size() * (k.interpolation == 2 ? 3 : 1) * static_cast<std::size_t>(k.width);
      if (k.values.size() != wanted) {
        r.fail("expected " + std::to_string(wanted / k.width) + " values for the " + std::to_string(k.times.size()) + " key times in " + where +
               " sampler " + std::to_string(ch.sampler) + ", found " + std::to_string(k.values.size() / k.width));
      }
      keyed.push_back(std::move(k));
    }
  }
  out.animated = !keyed.empty();

  // Frames at even times over the keys, as dense as the densest channel.
  double t0 = 0, t1 = 0;
  std::size_t densest = 1;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    const Keyed& k = keyed[i];
    t0 = i == 0 ? k.times.front() : std::min<double>(t0, k.times.front());
    t1 = i == 0 ? k.times.back() : std::max<double>(t1, k.times.back());
  }
  double frameTime = 1.0 / 30.0;
  int frames = 1;
  for (const Keyed& k : keyed) {
    if (k.times.size() > 1 && k.times.back() > k.times.front()) {
      const double ft = (static_cast<double>(k.times.back()) - k.times.front()) / static_cast<double>(k.times.size() - 1);
      if (densest == 1 || ft < frameTime) frameTime = ft;
      densest = std::max(densest, k.times.size());
    }
  }
  if (t1 > t0 && densest > 1) {
    // Never more than twice the keys of the densest channel (a stray key 1e-9 s from another
    // must not ask for billions of frames).
    const double wanted = std::floor((t1 - t0) / frameTime + 0.5) + 1;
    const double cap = 2.0 * static_cast<double>(densest) + 1;
    frames = static_cast<int>(std::min(wanted, cap));
    frameTime = (t1 - t0) / static_cast<double>(frames - 1);
    if (!std::isnormal(static_cast<float>(frameTime))) {
      frames = 1;
      frameTime = 1.0 / 30.0;
    }
  }

  RawClip clip;
  clip.frame_time = static_cast<float>(frameTime);
  clip.frames = frames;
  clip.joint_count = s.jointCount();
  clip.rotations.resize(static_cast<std::size_t>(frames) * s.jointCount());
  clip.track_of_joint.assign(s.jointCount(), -1);
  std::vector<glm::vec3> translations(static_cast<std::size_t>(frames) * s.jointCount());
  std::vector<glm::dmat4> local = staticLocal, world;
  std::vector<Transform> jointWorld(s.jointCount());
  for (int f = 0; f < frames; ++f) {
    const double t = t0 + frameTime * f;
    if (!keyed.empty()) {
      local = staticLocal;
      // Animated nodes: TRS from the node, each channel replacing its part.
      std::vector<std::tuple<int, glm::dvec3, glm::dquat, glm::dvec3>> trsOf;
      std::vector<int> slot(nodeCount, -1);
      for (const Keyed& k : keyed) {
        if (slot[k.node] < 0) {
          const tinygltf::Node& n = m.nodes[k.node];
          const glm::dvec3 tr = n.translation.size() == 3 ? glm::dvec3(n.translation[0], n.translation[1], n.translation[2]) : glm::dvec3(0.0);
          const glm::dquat q = n.rotation.size() == 4 ? glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]) : glm::dquat(1, 0, 0, 0);
          const glm::dvec3 sc = n.scale.size() == 3 ? glm::dvec3(n.scale[0], n.scale[1], n.scale[2]) : glm::dvec3(1.0);
          slot[k.node] = static_cast<int>(trsOf.size());
          trsOf.emplace_back(k.node, tr, q, sc);
        }
        auto& [node, tr, q, sc] = trsOf[slot[k.node]];
        const glm::dvec4 v = evaluate(k, t);
        if (k.path == 0) tr = glm::dvec3(v);
        else if (k.path == 1) q = glm::dquat(v.w, v.x, v.y, v.z);
        else sc = glm::dvec3(v);
      }
      for (const auto& [node, tr, q, sc] : trsOf) local[node] = detail::trsMatrix(tr, q, sc);
    }
    worlds(local, world);
    for (int j = 0; j < s.jointCount(); ++j) {
      jointWorld[j] = jointNodes[j] < 0 ? Transform{} : rigid(world[jointNodes[j]]);
      const int p = s.parent(j);
      const Transform l = p < 0 ? jointWorld[j] : inverse(jointWorld[p]) * jointWorld[j];
      clip.rotation(f, j) = glm::normalize(l.rotation);
      translations[static_cast<std::size_t>(f) * s.jointCount() + j] = l.translation;
    }
  }
  // Translation tracks where a joint's translation leaves its rest offset (by more than a
  // millionth of the rig's extent), and always on the root.
  float extent = 0;
  for (int j = 0; j < s.jointCount(); ++j) extent = std::max(extent, glm::length(s.restOffset(j)));
  const float tolerance = 1e-6f * std::max(extent, 1e-3f);
  std::vector<int> moving;
  for (int j = 0; j < s.jointCount(); ++j) {
    bool moves = j == 0;
    for (int f = 0; f < frames && !moves; ++f) moves = glm::distance(translations[static_cast<std::size_t>(f) * s.jointCount() + j], s.restOffset(j)) > tolerance;
    if (moves) {
      clip.track_of_joint[j] = clip.track_count++;
      moving.push_back(j);
    }
  }
  clip.translations.resize(static_cast<std::size_t>(frames) * clip.track_count);
  for (int f = 0; f < frames; ++f) {
    for (std::size_t t = 0; t < moving.size(); ++t) clip.translations[static_cast<std::size_t>(f) * clip.track_count + t] = translations[static_cast<std::size_t>(f) * s.jointCount() + moving[t]];
  }
  try {
    out.clip = buildClip(s, std::move(clip));
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("expected a usable animation, found ") + e.what());
  }
  return out;
}

std::vector<GltfAnimationInfo> listGltfAnimations(const std::string& path) {
  tinygltf::Model m;
  detail::loadGltfModel(path, m);
  const Reader r(m, path);
  std::vector<GltfAnimationInfo> out;
  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    const tinygltf::Animation& anim = m.animations[a];
    GltfAnimationInfo info;
    info.name = anim.name;
    info.channels = static_cast<int>(anim.channels.size());
    for (std::size_t c = 0; c < anim.samplers.size(); ++c) {
      const std::vector<float> times = r.floats(anim.samplers[c].input, 1, "animation " + std::to_string(a) + " sampler " + std::to_string(c) + " times");
      for (float t : times) info.duration_s = std::max(info.duration_s, t);
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace kine::formats
