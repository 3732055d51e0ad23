// Reading a glTF 2.0 skin and one animation as a kine skeleton and motion clip, placed as
// three.js and Blender place it (see gltf.h). The file is untrusted: every index, count,
// offset and length is checked against what it points into before it is used.
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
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

#include "formats/detail/gltf_access.h"
#include "formats/detail/gltf_anim.h"
#include "formats/detail/gltf_model.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "kine/rig/roles.h"

namespace kine::formats {

namespace {

using detail::GltfReader;
using detail::Keyed;

// The rigid part of a world matrix: its translation and the rotation nearest its 3x3 part
// (columns normalised and made orthogonal; a scale is thereby folded out, and positions,
// which the translation carries exactly, are what a reader sees).
Transform rigid(const glm::dmat4& m) {
  const glm::dmat4 r = detail::rigidPart(m);
  return Transform{glm::normalize(glm::quat(glm::quat_cast(glm::dmat3(r)))), glm::vec3(m[3])};
}

// A skin read as a skeleton: its joints' nodes and how far their node pose is from the bind pose.
struct BuiltSkin {
  Skeleton skeleton;
  std::vector<int> nodes;      // node of each joint, -1 for a synthetic root
  double node_pose_off = 0.0;  // the largest distance of a joint's node pose from its bind pose
  double bind_extent = 0.0;    // the largest distance between two joints in the bind pose
};

// What every skin of one file is read against: the file, its node tree and the nodes' static worlds.
struct SkinContext {
  const tinygltf::Model& m;
  const GltfReader& r;
  const std::vector<int>& parent_node;
  const std::vector<glm::dmat4>& static_world;
  int node_count = 0;
};

// The skin's joints in skeleton order, depth first from its root through the node children (a
// file we wrote reads back in our joint order); -1 first for a synthetic root, and the root
// node first when it is not a joint itself.
std::vector<int> skinJointOrder(const SkinContext& c, const tinygltf::Skin& sk, const std::vector<int>& jointOfNode) {
  const std::vector<int>& parentNode = c.parent_node;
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
    for (int a : chain) {
      bool common = true;
      for (int rt : roots) {
        bool under = false;
        for (int p = parentNode[rt]; p >= 0 && !under; p = parentNode[p]) under = p == a;
        common = common && under;
      }
      if (common) {
        rootNode = a;
        break;
      }
    }
    synthetic = rootNode < 0;
  }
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
    const std::vector<int>& kids = c.m.nodes[node].children;
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

// Rest worlds of the joints in `order`: the pose the skin was bound in, as glTF 2.0 defines
// skinning and three.js applies it. A vertex v of a skinned mesh lands at sum_i w_i *
// jointWorld_i * inverseBind_i * v (the mesh node's own transform ignored): in the bind pose
// every jointWorld_i * inverseBind_i is one transform G, the mesh stands at G * v, and joint i
// at G * inverse(inverseBind_i). G is read off the skin's root joint in its node pose: the
// identity for Blender, whose inverse bind matrices hold the armature's 0.01 scale and 90
// degree turn already (and whose vertices are in world metres), the armature's transform for a
// file whose matrices are in the armature's space. Nodes posed away from the bind (arms down
// over a T-pose skin) do not move it. Without inverse bind matrices, the node pose.
// `nodePoseOff` and `bindExtent` are set as BuiltSkin's fields.
std::vector<glm::dmat4> skinRestWorlds(const SkinContext& c, int k, const std::vector<int>& order, const std::vector<int>& jointOfNode,
                                       double& nodePoseOff, double& bindExtent) {
  const tinygltf::Skin& sk = c.m.skins[k];
  const std::vector<glm::dmat4>& staticWorld = c.static_world;
  std::vector<glm::dmat4> restWorld(order.size(), glm::dmat4(1.0));
  std::vector<float> ibm;
  if (sk.inverseBindMatrices >= 0) {
    ibm = c.r.floats(sk.inverseBindMatrices, 16, "the inverse bind matrices of skin " + std::to_string(k));
    if (ibm.size() < sk.joints.size() * 16) {
      c.r.fail("expected " + std::to_string(sk.joints.size()) + " inverse bind matrices in skin " + std::to_string(k) + ", found " +
               std::to_string(ibm.size() / 16));
    }
  }
  const auto inverseBind = [&](int joint, glm::dmat4& bind) {
    if (joint < 0 || ibm.empty()) return false;
    const glm::dmat4 inv = glm::dmat4(glm::make_mat4(&ibm[static_cast<std::size_t>(joint) * 16]));
    const double det = glm::determinant(inv);
    if (!std::isfinite(det) || std::fabs(det) < 1e-18) return false;
    bind = glm::inverse(inv);
    return true;
  };
  glm::dmat4 place(1.0);  // G
  for (int node : order) {
    glm::dmat4 bind;
    if (node >= 0 && inverseBind(jointOfNode[node], bind)) {
      place = staticWorld[node] * glm::inverse(bind);
      break;
    }
  }
  nodePoseOff = 0.0;  // how far the joints' node pose is from the bind pose
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int node = order[i];
    if (node < 0) continue;
    restWorld[i] = staticWorld[node];
    glm::dmat4 bind;
    if (inverseBind(jointOfNode[node], bind)) {
      restWorld[i] = place * bind;
      nodePoseOff = std::max(nodePoseOff, glm::distance(glm::dvec3(restWorld[i][3]), glm::dvec3(staticWorld[node][3])));
    }
  }
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const glm::dmat4& w : restWorld) {
    lo = glm::min(lo, glm::dvec3(w[3]));
    hi = glm::max(hi, glm::dvec3(w[3]));
  }
  bindExtent = order.empty() ? 0.0 : glm::distance(lo, hi);
  return restWorld;
}

// The joints in `order` at their rest worlds as a raw skeleton: names from the nodes (made
// unique), parents through the nodes that are not joints.
RawSkeleton skinRawSkeleton(const SkinContext& c, const std::vector<int>& order, const std::vector<glm::dmat4>& restWorld) {
  const std::vector<int>& parentNode = c.parent_node;
  std::vector<int> indexOfNode(c.node_count, -1);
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
    std::string base = node < 0 ? "root" : c.m.nodes[node].name;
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
  return raw;
}

BuiltSkin buildSkin(const SkinContext& c, int k) {
  const tinygltf::Skin& sk = c.m.skins[k];
  std::vector<int> jointOfNode(c.node_count, -1);
  for (std::size_t i = 0; i < sk.joints.size(); ++i) jointOfNode[sk.joints[i]] = static_cast<int>(i);
  std::vector<int> order = skinJointOrder(c, sk, jointOfNode);
  double nodePoseOff = 0.0, bindExtent = 0.0;
  const std::vector<glm::dmat4> restWorld = skinRestWorlds(c, k, order, jointOfNode, nodePoseOff, bindExtent);
  const RawSkeleton raw = skinRawSkeleton(c, order, restWorld);
  try {
    return BuiltSkin{buildSkeleton(raw), order, nodePoseOff, bindExtent};
  } catch (const std::invalid_argument& e) {
    c.r.fail(std::string("expected a skeleton in skin ") + std::to_string(k) + ", found " + e.what());
  }
}

// The skin asked for, or the first with the body roles (else skin 0), with the notes that say
// which and how its node pose stands; into out.skin, skin_note and pose_note.
BuiltSkin chooseSkin(const SkinContext& c, int asked, GltfAnimation& out) {
  const int skinCount = static_cast<int>(c.m.skins.size());
  int chosen = asked;
  std::optional<BuiltSkin> built;
  if (chosen < 0) {
    for (int k = 0; k < skinCount && chosen < 0; ++k) {
      BuiltSkin b = buildSkin(c, k);
      try {
        requireBodyRoles(b.skeleton, mapRoles(b.skeleton));
        chosen = k;
        built = std::move(b);
      } catch (const std::invalid_argument&) {
        // Not a body: try the next skin.
      }
    }
    if (chosen >= 0 && skinCount > 1) {
      out.skin_note = "skin " + std::to_string(chosen) + " of " + std::to_string(skinCount) + " (\"" + c.m.skins[chosen].name +
                      "\"), the first with the body roles; --skin to choose";
    }
    if (chosen < 0) {
      chosen = 0;
      if (skinCount > 1) out.skin_note = "skin 0 of " + std::to_string(skinCount) + ": none has the body roles; --skin to choose";
    }
  }
  if (!built) built = buildSkin(c, chosen);
  if (built->node_pose_off > 0.01 * built->bind_extent) {
    char said[200];
    std::snprintf(said, sizeof said, "the joints' node pose is up to %.3g m from the pose skin %d was bound in (its inverse bind matrices); "
                                     "the character is measured in its bind pose, as its skinned mesh shows it", built->node_pose_off, chosen);
    out.pose_note = said;
  }
  out.skin = chosen;
  return std::move(*built);
}

// Frames at even times over the keys, as dense as the densest channel.
struct FrameTimes {
  double t0 = 0;
  double frame_time = 1.0 / 30.0;
  int frames = 1;
};
FrameTimes frameTimes(const std::vector<Keyed>& keyed) {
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
  return FrameTimes{t0, frameTime, frames};
}

// Translation tracks where a joint's translation leaves its rest offset (by more than a
// millionth of the rig's extent), and always on the root: `translations` (frames x joints)
// into clip.translations and track_of_joint.
void addTranslationTracks(const Skeleton& s, const std::vector<glm::vec3>& translations, RawClip& clip) {
  const int frames = clip.frames;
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
}

// The animation sampled at `times` on the skeleton's joints (their nodes' worlds made local).
MotionClip sampleClip(const tinygltf::Model& m, const GltfReader& r, const detail::NodeTree& tree, const Skeleton& s,
                      const std::vector<int>& jointNodes, std::vector<Keyed> keyed, const FrameTimes& times) {
  const int frames = times.frames;
  RawClip clip;
  clip.frame_time = static_cast<float>(times.frame_time);
  clip.frames = frames;
  clip.joint_count = s.jointCount();
  clip.rotations.resize(static_cast<std::size_t>(frames) * s.jointCount());
  clip.track_of_joint.assign(s.jointCount(), -1);
  std::vector<glm::vec3> translations(static_cast<std::size_t>(frames) * s.jointCount());
  const std::vector<glm::dmat4>& staticLocal = tree.static_local;
  std::vector<glm::dmat4> local = staticLocal, world;
  const detail::NodeAnimator animator(m, std::move(keyed));
  std::vector<detail::NodeAnimator::Trs> trsScratch;
  std::vector<Transform> jointWorld(s.jointCount());
  for (int f = 0; f < frames; ++f) {
    const double t = times.t0 + times.frame_time * f;
    if (animator.animated()) animator.localsAt(t, staticLocal, local, trsScratch);
    tree.worlds(local, world);
    for (int j = 0; j < s.jointCount(); ++j) {
      jointWorld[j] = jointNodes[j] < 0 ? Transform{} : rigid(world[jointNodes[j]]);
      const int p = s.parent(j);
      const Transform l = p < 0 ? jointWorld[j] : inverse(jointWorld[p]) * jointWorld[j];
      clip.rotation(f, j) = glm::normalize(l.rotation);
      translations[static_cast<std::size_t>(f) * s.jointCount() + j] = l.translation;
    }
  }
  addTranslationTracks(s, translations, clip);
  try {
    return buildClip(s, std::move(clip));
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("expected a usable animation, found ") + e.what());
  }
}

}  // namespace

GltfAnimation readGltf(const std::string& path, const GltfReadOptions& options) {
  tinygltf::Model m;
  detail::loadGltfModel(path, m);
  const GltfReader r(m, path);
  const int nodeCount = static_cast<int>(m.nodes.size());

  // The node graph: indices in range, one parent at most, no cycles; static transforms finite.
  const detail::NodeTree tree = detail::checkedNodeTree(r);
  const std::vector<int>& parentNode = tree.parent;

  // Skins: indices checked; the one with the body roles, unless asked.
  const int skinCount = static_cast<int>(m.skins.size());
  if (skinCount == 0) r.fail("expected a skin with joints (a skinned skeleton), found none");
  detail::checkSkins(r);
  if (options.skin >= skinCount || options.skin < -1) {
    r.fail("--skin: expected a skin index from 0 to " + std::to_string(skinCount - 1) + ", found " + std::to_string(options.skin));
  }
  std::vector<glm::dmat4> staticWorld;
  tree.worlds(tree.static_local, staticWorld);

  GltfAnimation out;
  out.skins = skinCount;
  BuiltSkin built = chooseSkin(SkinContext{m, r, parentNode, staticWorld, nodeCount}, options.skin, out);
  out.joint_nodes = std::move(built.nodes);
  out.skeleton = std::move(built.skeleton);
  const Skeleton& s = out.skeleton;
  const std::vector<int>& jointNodes = out.joint_nodes;

  // The animation: its channels on any node, checked; those on a joint or above one count.
  std::vector<Keyed> keyed;
  const int animationIndex = detail::chosenAnimation(r, options.animation, options.animation_name);
  if (animationIndex >= 0) {
    std::vector<bool> relevant(nodeCount, false);
    for (int node : jointNodes) {
      for (int p = node; p >= 0; p = parentNode[p]) relevant[p] = true;
    }
    keyed = detail::readChannels(r, animationIndex, relevant);
  }
  out.animated = !keyed.empty();

  const FrameTimes times = frameTimes(keyed);
  out.start_time = times.t0;
  if (times.t0 > 1e-6) {
    char said[160];
    std::snprintf(said, sizeof said, "the animation's first key is at %.4g s: its frame 0 is that time (times shift by %.4g s)", times.t0, times.t0);
    out.time_note = said;
  }
  out.clip = sampleClip(m, r, tree, s, jointNodes, std::move(keyed), times);
  return out;
}

std::vector<GltfAnimationInfo> listGltfAnimations(const std::string& path) {
  tinygltf::Model m;
  detail::loadGltfModel(path, m);
  const GltfReader r(m, path);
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
