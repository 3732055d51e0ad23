#include "formats/gltf_character.h"

#include "formats/detail/gltf_body.h"
#include "formats/detail/gltf_character_keys.h"
#include "formats/detail/gltf_pack.h"
#include "formats/detail/gltf_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/detail/gltf_model.h"
#include "formats/input_error.h"
#include "formats/input_file.h"

namespace kine::formats {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool startsWithGlbMagic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && std::string(magic, 4) == "glTF";
}

bool isDataUri(const std::string& uri) { return uri.compare(0, 5, "data:") == 0; }

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned>(bytes[i]) << 16) | (i + 1 < bytes.size() ? static_cast<unsigned>(bytes[i + 1]) << 8 : 0u) |
                       (i + 2 < bytes.size() ? static_cast<unsigned>(bytes[i + 2]) : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

// tinygltf hands back images it decoded (data URIs) without their URI: write their bytes,
// kept as they were read (Image::as_is), back as a data URI of their own MIME type. Images
// with a URI (a file) or in a buffer view are left to tinygltf, which keeps both as they were.
bool writeImageAsItWas(const std::string*, const std::string*, const tinygltf::Image* image, bool, std::string* out_uri, void*) {
  if (!image->uri.empty() || image->bufferView >= 0 || !image->as_is || image->image.empty()) return false;
  *out_uri = "data:" + (image->mimeType.empty() ? std::string("application/octet-stream") : image->mimeType) + ";base64," + base64(image->image);
  return true;
}

struct NodeTrs {
  glm::dvec3 t{0.0};
  glm::dquat q{1, 0, 0, 0};
  glm::dvec3 s{1.0};
};

NodeTrs nodeTrs(const tinygltf::Node& n) {
  NodeTrs out;
  if (n.translation.size() == 3) out.t = glm::dvec3(n.translation[0], n.translation[1], n.translation[2]);
  if (n.rotation.size() == 4) out.q = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) out.s = glm::dvec3(n.scale[0], n.scale[1], n.scale[2]);
  return out;
}

// A local matrix as translation, rotation and (per axis, sign on z for a mirror) scale.
NodeTrs decompose(const glm::dmat4& m) {
  NodeTrs out;
  out.t = glm::dvec3(m[3]);
  glm::dvec3 c[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
  for (int k = 0; k < 3; ++k) out.s[k] = glm::length(c[k]);
  if (glm::dot(glm::cross(c[0], c[1]), c[2]) < 0) out.s.z = -out.s.z;
  const glm::dmat4 r = detail::rigidPart(glm::dmat4(glm::dvec4(c[0], 0), glm::dvec4(c[1], 0), glm::dvec4(c[2] * (out.s.z < 0 ? -1.0 : 1.0), 0),
                                            glm::dvec4(0, 0, 0, 1)));
  out.q = glm::normalize(glm::quat_cast(glm::dmat3(r)));
  return out;
}

glm::dmat4 matrixOf(const Transform& t) {
  return detail::trsMatrix(glm::dvec3(t.translation), glm::dquat(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z), glm::dvec3(1.0));
}

std::string fileStem(const std::string& path) { return fs::path(path).stem().string(); }

}  // namespace

std::vector<detail::GltfNodeKeys> detail::characterNodeKeys(const tinygltf::Model& m, const std::string& character, const GltfAnimation& rig,
                                                            const MotionClip& clip, double metresPerUnit) {
  const Skeleton& s = rig.skeleton;
  const int nodeCount = static_cast<int>(m.nodes.size());
  std::vector<int> parentNode(nodeCount, -1);
  for (int n = 0; n < nodeCount; ++n) {
    for (int c : m.nodes[n].children) {
      if (c >= 0 && c < nodeCount) parentNode[c] = n;
    }
  }
  std::vector<int> depth(nodeCount, 0);
  for (int n = 0; n < nodeCount; ++n) {
    int d = 0;
    for (int p = parentNode[n]; p >= 0 && d <= nodeCount; p = parentNode[p]) ++d;
    if (d > nodeCount) throw InputError(character + ": expected a node tree, found a cycle through node " + std::to_string(n));
    depth[n] = d;
  }
  std::vector<int> byDepth(nodeCount);
  for (int n = 0; n < nodeCount; ++n) byDepth[n] = n;
  std::stable_sort(byDepth.begin(), byDepth.end(), [&](int a, int b) { return depth[a] < depth[b]; });

  std::vector<int> jointOfNode(nodeCount, -1);
  for (int j = 0; j < s.jointCount(); ++j) {
    const int node = rig.joint_nodes[j];
    if (node < -1 || node >= nodeCount) {
      throw std::invalid_argument("glTF character: expected joint nodes below " + std::to_string(nodeCount) + ", got " + std::to_string(node));
    }
    if (node < 0) continue;  // a synthetic root: no node to drive
    if (m.nodes[node].matrix.size() == 16) {
      throw InputError(character + ": expected joint nodes given by translation, rotation and scale (an animation cannot drive a matrix), found node " +
                       std::to_string(node) + " ('" + m.nodes[node].name + "') with a matrix");
    }
    jointOfNode[node] = j;
  }

  std::vector<glm::dmat4> staticLocal(nodeCount), staticWorld(nodeCount);
  for (int n = 0; n < nodeCount; ++n) staticLocal[n] = detail::nodeMatrix(m.nodes[n]);
  for (int n : byDepth) staticWorld[n] = parentNode[n] < 0 ? staticLocal[n] : staticWorld[parentNode[n]] * staticLocal[n];
  // S_n: what is left of the node's world once its rigid part is taken out (scale).
  std::vector<glm::dmat4> residual(nodeCount, glm::dmat4(1.0));
  for (int n = 0; n < nodeCount; ++n) {
    if (jointOfNode[n] >= 0) residual[n] = glm::inverse(detail::rigidPart(staticWorld[n])) * staticWorld[n];
  }

  const int frames = clip.frameCount();
  std::vector<NodeTrs> keys(static_cast<std::size_t>(frames) * nodeCount);
  std::vector<glm::dmat4> world(nodeCount);
  Pose pose(s);
  for (int f = 0; f < frames; ++f) {
    poseAtFrame(s, clip, f, pose);
    for (int n : byDepth) {
      const glm::dmat4 parent = parentNode[n] < 0 ? glm::dmat4(1.0) : world[parentNode[n]];
      const int j = jointOfNode[n];
      if (j < 0) {
        world[n] = parent * staticLocal[n];
        continue;
      }
      Transform inFile = pose.world[j];  // metres, back into the file's units
      inFile.translation /= static_cast<float>(metresPerUnit);
      world[n] = matrixOf(inFile) * residual[n];
      keys[static_cast<std::size_t>(f) * nodeCount + n] = decompose(glm::inverse(parent) * world[n]);
    }
  }

  // In joint order (root first), so that the file reads in the skeleton's order.
  std::vector<detail::GltfNodeKeys> out;
  for (int j = 0; j < s.jointCount(); ++j) {
    const int n = rig.joint_nodes[j];
    if (n < 0) continue;
    const NodeTrs rest = nodeTrs(m.nodes[n]);
    const glm::dmat3 parentLinear = parentNode[n] < 0 ? glm::dmat3(1.0) : glm::dmat3(staticWorld[parentNode[n]]);
    bool moves = j == 0 || clip.hasTranslation(j), scales = false;
    for (int f = 0; f < frames; ++f) {
      const NodeTrs& k = keys[static_cast<std::size_t>(f) * nodeCount + n];
      // Off the node's translation by more than a micrometre in the world, or off its scale.
      moves = moves || glm::length(parentLinear * (k.t - rest.t)) > 1e-6;
      for (int c = 0; c < 3; ++c) scales = scales || std::fabs(k.s[c] - rest.s[c]) > 1e-6 * std::max(1.0, std::fabs(rest.s[c]));
    }
    detail::GltfNodeKeys keysOf;
    keysOf.node = n;
    keysOf.moves = moves;
    keysOf.scales = scales;
    std::vector<float>& rotation = keysOf.rotation;
    std::vector<float>& translation = keysOf.translation;
    std::vector<float>& scale = keysOf.scale;
    glm::dquat previous = rest.q;
    for (int f = 0; f < frames; ++f) {
      const NodeTrs& k = keys[static_cast<std::size_t>(f) * nodeCount + n];
      glm::quat q = glm::normalize(glm::quat(k.q));
      if (glm::dot(glm::dquat(q), previous) < 0) q = -q;
      previous = glm::dquat(q);
      rotation.insert(rotation.end(), {q.x, q.y, q.z, q.w});
      translation.insert(translation.end(), {static_cast<float>(k.t.x), static_cast<float>(k.t.y), static_cast<float>(k.t.z)});
      scale.insert(scale.end(), {static_cast<float>(k.s.x), static_cast<float>(k.s.y), static_cast<float>(k.s.z)});
    }
    out.push_back(std::move(keysOf));
  }
  return out;
}

namespace {

// The new animation's channels for the joint nodes (see gltf_character.h).
tinygltf::Animation buildAnimation(tinygltf::Model& m, const std::string& character, const GltfAnimation& rig, const MotionClip& clip,
                                   const std::string& name, double metresPerUnit) {
  const std::vector<detail::GltfNodeKeys> keys = detail::characterNodeKeys(m, character, rig, clip, metresPerUnit);
  tinygltf::Animation anim;
  anim.name = name;
  const int frames = clip.frameCount();
  std::vector<float> times(frames);
  for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(static_cast<double>(f) * clip.frameTime());
  detail::GltfPacker pack(m);
  const int input = pack.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
  auto channel = [&](int node, const char* path, const std::vector<float>& values, int components, int type) {
    detail::addLinearChannel(anim, input, pack.floats(values, components, type, 0, false), node, path);
  };
  for (const detail::GltfNodeKeys& k : keys) {
    if (k.moves) channel(k.node, "translation", k.translation, 3, TINYGLTF_TYPE_VEC3);
    channel(k.node, "rotation", k.rotation, 4, TINYGLTF_TYPE_VEC4);
    if (k.scales) channel(k.node, "scale", k.scale, 3, TINYGLTF_TYPE_VEC3);
  }
  return anim;
}

}  // namespace

std::vector<FileContents> characterAnimationFiles(const std::string& character, const GltfAnimation& rig, const MotionClip& clip,
                                                  const std::string& outPath, const CharacterAnimationOptions& options) {
  if (options.name.empty()) throw std::invalid_argument("glTF character: expected an animation name, got an empty one");
  if (clip.jointCount() != rig.skeleton.jointCount() || clip.frameCount() < 1 ||
      rig.joint_nodes.size() != static_cast<std::size_t>(rig.skeleton.jointCount())) {
    throw std::invalid_argument("glTF character: expected a motion of the character's " + std::to_string(rig.skeleton.jointCount()) + " joints");
  }
  const std::string target = resolveOutputPath(outPath);
  const std::string ext = lower(fs::path(target).extension().string());
  // The output's container is its extension's (a device takes the character's).
  const bool binary = ext == ".glb" || (ext != ".gltf" && isSpecialFile(outPath) && startsWithGlbMagic(character));
  if (!binary && ext != ".gltf") {
    throw std::invalid_argument("-o: expected a file ending in .glb or .gltf for the character '" + character + "', got '" + outPath + "'");
  }

  tinygltf::Model m;
  detail::loadGltfModel(character, m, true);

  // The name: new unless replacing, and then one that exists.
  int replaced = -1;
  std::string names;
  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    if (m.animations[a].name == options.name && replaced < 0) replaced = static_cast<int>(a);
    names += (a ? ", '" : "'") + m.animations[a].name + "'";
  }
  if (names.empty()) names = "none";
  if (options.replace && replaced < 0) {
    throw InputError(character + ": expected an animation called '" + options.name + "' to replace, found only " + names);
  }
  if (!options.replace && replaced >= 0) {
    throw InputError(character + ": expected a new animation name, found '" + options.name + "' already there (--replace '" + options.name +
                     "' to replace it, or --name to choose another)");
  }

  // The data goes at the end of buffer 0: a GLB's BIN chunk, a .gltf's first buffer (a file or a
  // data URI, as it was); a file without buffers gets one.
  if (m.buffers.empty()) m.buffers.emplace_back();
  const std::vector<std::string> originalUris = [&] {
    std::vector<std::string> u;
    for (const tinygltf::Buffer& b : m.buffers) u.push_back(b.uri);
    return u;
  }();
  // In a GLB, buffer 0 is the BIN chunk (whatever it was); the other buffers tinygltf embeds.
  if (binary) m.buffers[0].uri.clear();
  // An image that was a data URI goes into a buffer view of a GLB (the validator warns of data
  // URIs in a GLB), its bytes as they were.
  for (tinygltf::Image& image : m.images) {
    if (!binary || !image.uri.empty() || image.bufferView >= 0 || !image.as_is || image.image.empty()) continue;
    image.bufferView = detail::GltfPacker(m).view(image.image.data(), image.image.size(), 0);
  }

  if (options.scene && options.metres_per_unit != 1.0) {
    throw InputError(character + ": expected a character in metres to add the door scene to, found one in units of " +
                     std::to_string(options.metres_per_unit) + " m");
  }
  tinygltf::Animation anim = buildAnimation(m, character, rig, clip, options.name, options.metres_per_unit);
  if (options.scene) detail::addDoorScene(m, *options.scene, clip, anim);
  if (replaced >= 0) m.animations[replaced] = std::move(anim);
  else m.animations.push_back(std::move(anim));

  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(writeImageAsItWas, nullptr);
  const std::string serialised = detail::checkedTinygltfBytes(writer, m, binary, target);
  std::vector<FileContents> files;
  const fs::path inFolder(detail::gltfFolder(character));
  const fs::path outFolder = fs::weakly_canonical(fs::absolute(fs::path(target)).parent_path());
  std::vector<FileContents> beside;
  nlohmann::ordered_json j;
  if (!binary) j = nlohmann::ordered_json::parse(serialised);
  // tinygltf writes every buffer of a .gltf stream as a data URI: files go back to being files
  // (buffer 0, a file or a GLB's BIN chunk, as OUT.bin).
  for (std::size_t k = 0; k < m.buffers.size() && !binary; ++k) {
    const std::string& uri = originalUris[k];
    if (isDataUri(uri)) continue;
    if (k == 0) {
      const std::string bin = fileStem(target) + ".bin";
      j["buffers"][0]["uri"] = bin;
      beside.push_back({(outFolder / bin).string(), std::string(m.buffers[0].data.begin(), m.buffers[0].data.end())});
    } else if (!uri.empty()) {
      j["buffers"][k]["uri"] = uri;
      if (outFolder != inFolder) {
        beside.push_back({(outFolder / percentDecoded(uri)).string(), std::string(m.buffers[k].data.begin(), m.buffers[k].data.end())});
      }
    }
  }
  // Image files keep their URIs; in another folder they come along.
  if (outFolder != inFolder) {
    for (std::size_t k = 0; k < m.images.size(); ++k) {
      const tinygltf::Image& image = m.images[k];
      if (image.uri.empty() || isDataUri(image.uri)) continue;
      const fs::path rel = fs::path(percentDecoded(image.uri)).lexically_normal();
      if (rel.is_absolute() || rel.empty() || *rel.begin() == "..") continue;  // outside the folder: left as the file had it
      std::error_code ec;
      if (!fs::exists(fs::symlink_status(inFolder / rel, ec))) continue;  // a missing image stays missing
      // The one rule for a glTF's external files (no symbolic link, inside the folder, regular).
      beside.push_back({(outFolder / rel).string(), readGltfExternalFile(character, image.uri, "image " + std::to_string(k) + "'s URI")});
    }
  }
  files.push_back({outPath, binary ? serialised : j.dump(2) + "\n"});
  files.insert(files.end(), beside.begin(), beside.end());
  return files;
}

void writeCharacterAnimation(const std::string& character, const GltfAnimation& rig, const MotionClip& clip, const std::string& outPath,
                             const CharacterAnimationOptions& options) {
  std::vector<FileContents> files = characterAnimationFiles(character, rig, clip, outPath, options);
  if (files.size() == 1) return writeFileAtomically(files[0].path, files[0].contents);
  // The buffers and images first: a reader never meets the new .gltf without them.
  std::rotate(files.begin(), files.begin() + 1, files.end());
  writeFilesAtomically(files);
}

}  // namespace kine::formats
