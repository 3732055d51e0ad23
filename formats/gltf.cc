#include "formats/gltf.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <new>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>

#include "formats/atomic_file.h"
#include "formats/detail/gltf_body.h"
#include "formats/detail/gltf_pack.h"
#include "formats/detail/gltf_scene.h"

namespace kine::formats {

namespace {

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;

using Packer = detail::GltfPacker;

// Flat-shaded triangles of a box (OpenMesh builds the faces and their normals), in `frame`.
void appendBox(const Obb& box, const glm::mat4& frame, int joint, std::vector<float>& positions, std::vector<float>& normals,
               std::vector<std::uint8_t>* joints, std::vector<float>* weights) {
  Mesh mesh;
  glm::vec3 c[8];
  corners(box, c);
  Mesh::VertexHandle v[8];
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 p = glm::vec3(frame * glm::vec4(c[k], 1.0f));
    v[k] = mesh.add_vertex(Mesh::Point(p.x, p.y, p.z));
  }
  // Corner k has bit i set for +axis i. Faces wound counter-clockwise seen from outside
  // (the box axes are right-handed).
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    mesh.add_face(v[q[0]], v[q[1]], v[q[2]]);
    mesh.add_face(v[q[0]], v[q[2]], v[q[3]]);
  }
  mesh.request_face_normals();
  mesh.update_face_normals();
  for (const Mesh::FaceHandle f : mesh.faces()) {
    Mesh::Normal n = mesh.normal(f);
    if (n.norm() == 0.0f) n = Mesh::Normal(0, 1, 0);  // a flat box's zero-area side
    for (const Mesh::VertexHandle fv : mesh.fv_range(f)) {
      const Mesh::Point p = mesh.point(fv);
      positions.insert(positions.end(), {p[0], p[1], p[2]});
      normals.insert(normals.end(), {n[0], n[1], n[2]});
      if (joints) joints->insert(joints->end(), {static_cast<std::uint8_t>(joint), 0, 0, 0});
      if (weights) weights->insert(weights->end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
  }
  mesh.release_face_normals();
}

int material(tinygltf::Model& m, const std::string& name, glm::vec4 colour, double metallic, double roughness) {
  tinygltf::Material mat;
  mat.name = name;
  mat.pbrMetallicRoughness.baseColorFactor = {colour.r, colour.g, colour.b, colour.a};
  mat.pbrMetallicRoughness.metallicFactor = metallic;
  mat.pbrMetallicRoughness.roughnessFactor = roughness;
  m.materials.push_back(mat);
  return static_cast<int>(m.materials.size()) - 1;
}

std::vector<double> quatValues(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

std::string replaceExtension(const std::string& name, const std::string& ext) {
  const std::size_t slash = name.find_last_of('/'), dot = name.find_last_of('.');
  return (dot == std::string::npos || (slash != std::string::npos && dot < slash) ? name : name.substr(0, dot)) + ext;
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The scene objects (wall, door, knob) as box meshes in nodes of their own under root nodes of
// scene `sceneIndex`, hinged objects under a node per hinge at its pivot, carried ones (a cup)
// under a node per mover at the origin; returns the hinge and mover nodes. Data at the end of
// buffer 0.
using SceneNodes = detail::GltfSceneNodes;
// Under `parent` (a node; -1: roots of the scene), names prefixed with `prefix`; with `share`,
// materials and box meshes of one size and material are made once for all calls.
SceneNodes addSceneObjects(tinygltf::Model& m, Packer& pack, const Scene& scene, int sceneIndex, int parent = -1, const std::string& prefix = "",
                           detail::GltfSceneShare* share = nullptr) {
  SceneNodes nodes;
  std::vector<int>& hingeNodes = nodes.hinges;
  const auto attach = [&](int node) {
    if (parent >= 0) m.nodes[parent].children.push_back(node);
    else m.scenes[sceneIndex].nodes.push_back(node);
  };
  for (const SceneHinge& h : scene.hinges) {
    tinygltf::Node n;
    n.name = prefix + h.name;
    n.translation = {h.pivot.x, h.pivot.y, h.pivot.z};
    m.nodes.push_back(n);
    hingeNodes.push_back(static_cast<int>(m.nodes.size()) - 1);
    attach(hingeNodes.back());
  }
  for (const SceneMover& mv : scene.movers) {
    tinygltf::Node n;
    n.name = prefix + mv.name;
    m.nodes.push_back(n);
    nodes.movers.push_back(static_cast<int>(m.nodes.size()) - 1);
    attach(nodes.movers.back());
  }
  detail::GltfSceneShare own;
  detail::GltfSceneShare& materials = share ? *share : own;
  if (materials.wall < 0) materials.wall = material(m, "wall", {0.85f, 0.84f, 0.80f, 1.0f}, 0.0, 0.9);
  if (materials.door < 0) materials.door = material(m, "door", {0.55f, 0.36f, 0.20f, 1.0f}, 0.0, 0.6);
  if (materials.knob < 0) materials.knob = material(m, "knob", {0.83f, 0.69f, 0.22f, 1.0f}, 1.0, 0.3);
  if (materials.carried < 0 && !scene.movers.empty()) materials.carried = material(m, "carried", {0.20f, 0.45f, 0.80f, 1.0f}, 0.0, 0.4);
  const int wallMaterial = materials.wall, doorMaterial = materials.door, knobMaterial = materials.knob, carriedMaterial = materials.carried;
  for (const SceneObject& obj : scene.objects) {
    const int objectMaterial = obj.mover >= 0 ? carriedMaterial : obj.name == "knob" ? knobMaterial : obj.name == "door" ? doorMaterial : wallMaterial;
    const std::array<float, 4> key = {obj.box.half_extents.x, obj.box.half_extents.y, obj.box.half_extents.z, static_cast<float>(objectMaterial)};
    int meshIndex = -1;
    if (share) {
      const auto it = share->meshes.find(key);
      if (it != share->meshes.end()) meshIndex = it->second;
    }
    if (meshIndex < 0) {
      // The mesh is the box centred at its node, the node carries the box's pose.
      Obb local = obj.box;
      local.center = glm::vec3(0.0f);
      local.axes = glm::mat3(1.0f);
      std::vector<float> positions, normals;
      appendBox(local, glm::mat4(1.0f), 0, positions, normals, nullptr, nullptr);
      tinygltf::Primitive p;
      p.attributes["POSITION"] = pack.floats(positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      p.attributes["NORMAL"] = pack.floats(normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      p.material = objectMaterial;
      p.mode = TINYGLTF_MODE_TRIANGLES;
      tinygltf::Mesh mesh;
      mesh.name = obj.name;
      mesh.primitives.push_back(p);
      m.meshes.push_back(mesh);
      meshIndex = static_cast<int>(m.meshes.size()) - 1;
      if (share) share->meshes[key] = meshIndex;
    }
    tinygltf::Node n;
    n.name = prefix + obj.name;
    n.mesh = meshIndex;
    const glm::vec3 origin = obj.hinge >= 0 ? scene.hinges[obj.hinge].pivot : glm::vec3(0.0f);
    const glm::vec3 t = obj.box.center - origin;
    n.translation = {t.x, t.y, t.z};
    const glm::quat q = glm::normalize(glm::quat_cast(obj.box.axes));
    if (std::fabs(q.w) < 1.0f - 1e-7f) n.rotation = quatValues(q);
    m.nodes.push_back(n);
    const int index = static_cast<int>(m.nodes.size()) - 1;
    if (obj.hinge >= 0) m.nodes[hingeNodes[obj.hinge]].children.push_back(index);
    else if (obj.mover >= 0) m.nodes[nodes.movers[obj.mover]].children.push_back(index);
    else attach(index);
  }
  return nodes;
}

// The hinges' swing as rotation channels of `anim` keyed at `input` (one key per clip frame);
// a hinge that never moves gets none.
void addHingeChannels(tinygltf::Model& m, Packer& pack, tinygltf::Animation& anim, int input, const Scene& scene, const MotionClip& clip,
                      const SceneNodes& nodes) {
  const std::vector<int>& hingeNodes = nodes.hinges;
  const int frames = clip.frameCount();
  // Movers: a translation channel each, when it moves.
  for (std::size_t mv = 0; mv < scene.movers.size() && static_cast<int>(mv) < clip.moverCount(); ++mv) {
    std::vector<float> values;
    bool moves = false;
    for (int f = 0; f < frames; ++f) {
      const glm::vec3& t = clip.mover(f, static_cast<int>(mv));
      moves = moves || t != clip.mover(0, static_cast<int>(mv));
      values.insert(values.end(), {t.x, t.y, t.z});
    }
    const glm::vec3& t0 = clip.mover(0, static_cast<int>(mv));
    if (t0 != glm::vec3(0.0f)) m.nodes[nodes.movers[mv]].translation = {t0.x, t0.y, t0.z};
    if (moves) detail::addLinearChannel(anim, input, pack.floats(values, 3, TINYGLTF_TYPE_VEC3, 0, false), nodes.movers[mv], "translation");
  }
  for (std::size_t h = 0; h < scene.hinges.size() && static_cast<int>(h) < clip.hingeCount(); ++h) {
    std::vector<float> values;
    bool moves = false;
    for (int f = 0; f < frames; ++f) {
      const float angle = clip.hinge(f, static_cast<int>(h));
      moves = moves || angle != clip.hinge(0, static_cast<int>(h));
      const glm::quat q = glm::angleAxis(angle, scene.hinges[h].axis);
      values.insert(values.end(), {q.x, q.y, q.z, q.w});
    }
    if (!moves) continue;
    const float a0 = clip.hinge(0, static_cast<int>(h));
    if (a0 != 0.0f) m.nodes[hingeNodes[h]].rotation = quatValues(glm::angleAxis(a0, scene.hinges[h].axis));
    detail::addLinearChannel(anim, input, pack.floats(values, 4, TINYGLTF_TYPE_VEC4, 0, false), hingeNodes[h], "rotation");
  }
}

}  // namespace

GltfBytes gltfBytes(const Skeleton& s, const MotionClip& clip, const Scene* scene, const std::string& fileName,
                    const GltfWriteOptions& o) {
  if (clip.jointCount() != s.jointCount() || clip.frameCount() < 1) {
    throw std::invalid_argument("glTF: expected a motion of the skeleton's " + std::to_string(s.jointCount()) + " joints");
  }
  if (s.jointCount() > 255) throw std::invalid_argument("glTF: expected at most 255 joints, got " + std::to_string(s.jointCount()));
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = o.generator;
  Packer pack(m);
  m.scenes.resize(1);
  m.defaultScene = 0;

  const detail::GltfCharacterNodes character = detail::addCharacter(m, pack, s, clip);
  const int firstJointNode = character.first_joint;

  // Scene objects: a box mesh each, in its own node; hinged objects under their hinge node.
  const SceneNodes hingeNodes = scene ? addSceneObjects(m, pack, *scene, 0) : SceneNodes();

  // Animation: times from 0, strictly increasing; rotations with continuous sign.
  const int frames = clip.frameCount();
  if (frames > 1) {
    tinygltf::Animation anim;
    anim.name = "action";
    std::vector<float> times(frames);
    for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(static_cast<double>(f) * clip.frameTime());
    const int input = pack.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
    std::vector<int> keyFrames(frames);
    for (int f = 0; f < frames; ++f) keyFrames[f] = f;
    detail::addCharacterChannels(anim, pack, input, s, clip, firstJointNode, keyFrames);
    if (scene) addHingeChannels(m, pack, anim, input, *scene, clip, hingeNodes);
    m.animations.push_back(anim);
  }

  return detail::serialiseModel(m, fileName, o.binary);
}

void writeGltf(const Skeleton& s, const MotionClip& clip, const Scene* scene, const std::string& path, const GltfWriteOptions& o) {
  // Through a symlink, the .bin goes beside the file the JSON lands in, named as it says.
  const std::string target = resolveOutputPath(path);
  detail::writeGltfBytes(gltfBytes(s, clip, scene, target, o), path, o.binary);
}

namespace detail {

std::string checkedTinygltfBytes(tinygltf::TinyGLTF& writer, tinygltf::Model& m, bool binary, const std::string& shown_path) {
  std::ostringstream stream;
  bool ok = false;
  try {
    ok = binary ? writer.WriteGltfSceneToStream(&m, stream, false, true) : writer.WriteGltfSceneToStream(&m, stream, true, false);
  } catch (const std::bad_alloc&) {
    throw OutputError("cannot write " + shown_path + ": out of memory while serialising the glTF");
  }
  if (!ok) throw OutputError("cannot write " + shown_path + ": tinygltf could not serialise the model");
  if (stream.fail()) {
    throw OutputError("cannot write " + shown_path + ": out of memory while serialising the glTF (nothing written)");
  }
  std::string bytes = stream.str();
  if (binary) {
    // GLB header: magic "glTF", version 2, the total length (little-endian uint32).
    std::uint32_t length = 0;
    if (bytes.size() >= 12) {
      for (int k = 0; k < 4; ++k) length |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
    }
    if (bytes.size() < 12 || bytes.compare(0, 4, "glTF") != 0 || length != bytes.size()) {
      throw OutputError("cannot write " + shown_path + ": the GLB came out " + std::to_string(bytes.size()) +
                       " bytes long where its header says " + std::to_string(length) + " (out of memory?)");
    }
  }
  return bytes;
}

GltfBytes serialiseModel(tinygltf::Model& m, const std::string& fileName, bool binary) {
  GltfBytes out;
  tinygltf::TinyGLTF writer;
  if (binary) {
    out.main = checkedTinygltfBytes(writer, m, true, fileName);
    return out;
  }
  // .gltf: tinygltf embeds buffers in a stream; point the buffer at a .bin beside the file.
  out.bin.assign(m.buffers[0].data.begin(), m.buffers[0].data.end());
  out.bin_name = replaceExtension(baseName(fileName), ".bin");
  m.buffers[0].data.clear();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(checkedTinygltfBytes(writer, m, false, fileName));
  j["buffers"] = nlohmann::ordered_json::array({{{"byteLength", out.bin.size()}, {"uri", out.bin_name}}});
  out.main = j.dump(2) + "\n";
  return out;
}

void writeGltfBytes(const GltfBytes& bytes, const std::string& path, bool binary) {
  if (binary) return writeFileAtomically(path, bytes.main);
  // Through a symlink, the .bin goes beside the file the JSON lands in, named as it says.
  writeFilesAtomically({{replaceExtension(resolveOutputPath(path), ".bin"), bytes.bin}, {path, bytes.main}});
}

int addMaterial(tinygltf::Model& m, const std::string& name, glm::vec4 colour, double metallic, double roughness) {
  return material(m, name, colour, metallic, roughness);
}

GltfCharacterNodes addCharacter(tinygltf::Model& m, GltfPacker& pack, const Skeleton& s, const MotionClip& clip, const GltfCharacterStyle& style) {
  GltfCharacterNodes out;
  // Skeleton nodes, posed as in the first frame (joints that never move keep that pose).
  const int firstJointNode = static_cast<int>(m.nodes.size());
  out.first_joint = firstJointNode;
  for (int j = 0; j < s.jointCount(); ++j) {
    tinygltf::Node n;
    n.name = style.joint_names.empty() ? s.name(j) : style.joint_names[j];
    const glm::vec3 t = clip.translation(0, j);
    n.translation = {t.x, t.y, t.z};
    const glm::quat q = glm::normalize(clip.rotation(0, j));
    n.rotation = quatValues(q);
    m.nodes.push_back(n);
  }
  for (int j = 1; j < s.jointCount(); ++j) m.nodes[firstJointNode + s.parent(j)].children.push_back(firstJointNode + j);
  if (style.parent >= 0) m.nodes[style.parent].children.push_back(firstJointNode);
  else m.scenes[style.scene].nodes.push_back(firstJointNode);

  // Skin: every joint, inverse bind matrices from the rest pose (or a character's before).
  const Pose rest(s);
  tinygltf::Skin skin;
  skin.name = style.skin_name;
  skin.skeleton = firstJointNode;
  for (int j = 0; j < s.jointCount(); ++j) skin.joints.push_back(firstJointNode + j);
  if (style.shared) {
    out.data = *style.shared;
  } else {
    std::vector<float> ibm;
    for (int j = 0; j < s.jointCount(); ++j) {
      const glm::mat4 inv = glm::inverse(rest.world[j].matrix());
      ibm.insert(ibm.end(), glm::value_ptr(inv), glm::value_ptr(inv) + 16);
    }
    out.data.inverse_bind = pack.floats(ibm, 16, TINYGLTF_TYPE_MAT4, 0, false);
  }
  skin.inverseBindMatrices = out.data.inverse_bind;
  m.skins.push_back(skin);
  out.skin = static_cast<int>(m.skins.size()) - 1;

  // Body mesh: the body boxes at the rest pose, each vertex bound to its bone.
  if (!style.shared) {
    std::vector<float> positions, normals, weights;
    std::vector<std::uint8_t> joints;
    for (int j = 0; j < s.jointCount(); ++j) {
      if (s.box(j)) appendBox(*s.box(j), rest.world[j].matrix(), j, positions, normals, &joints, &weights);
    }
    if (!positions.empty()) {
      out.data.positions = pack.floats(positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      out.data.normals = pack.floats(normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      out.data.joints = pack.integers(joints.data(), joints.size() / 4, 4, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4,
                                      TINYGLTF_TARGET_ARRAY_BUFFER);
      out.data.weights = pack.floats(weights, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
  }
  if (out.data.positions >= 0) {
    // A mesh object of its own (over the shared accessors): readers that bind a mesh to one
    // skin (Assimp) keep each character on its own joints.
    const int bodyMaterial = style.material >= 0 ? style.material : material(m, "body", {0.55f, 0.62f, 0.75f, 1.0f}, 0.0, 0.7);
    tinygltf::Primitive p;
    p.attributes["POSITION"] = out.data.positions;
    p.attributes["NORMAL"] = out.data.normals;
    p.attributes["JOINTS_0"] = out.data.joints;
    p.attributes["WEIGHTS_0"] = out.data.weights;
    p.material = bodyMaterial;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = style.mesh_name;
    mesh.primitives.push_back(p);
    m.meshes.push_back(mesh);
    tinygltf::Node n;
    n.name = style.body_node_name;
    n.mesh = static_cast<int>(m.meshes.size()) - 1;
    n.skin = out.skin;
    m.nodes.push_back(n);
    out.body = static_cast<int>(m.nodes.size()) - 1;
    m.scenes[style.scene].nodes.push_back(out.body);
  }
  return out;
}

std::vector<GltfChannelOutput> addCharacterChannelOutputs(GltfPacker& pack, const Skeleton& s, const MotionClip& clip, const std::vector<int>& frames) {
  std::vector<GltfChannelOutput> out;
  // Translation channels: the root always, and every joint with a translation track.
  for (int j = 0; j < s.jointCount(); ++j) {
    if (j != 0 && !clip.hasTranslation(j)) continue;
    std::vector<float> values;
    for (const int f : frames) {
      const glm::vec3& t = clip.translation(f, j);
      values.insert(values.end(), {t.x, t.y, t.z});
    }
    out.push_back({j, "translation", pack.floats(values, 3, TINYGLTF_TYPE_VEC3, 0, false)});
  }
  const int f0 = frames.empty() ? 0 : frames.front();
  for (int j = 0; j < s.jointCount(); ++j) {
    bool moves = false;
    for (std::size_t k = 1; k < frames.size() && !moves; ++k) moves = std::fabs(glm::dot(clip.rotation(frames[k], j), clip.rotation(f0, j))) < 1.0f - 1e-7f;
    if (!moves) continue;
    std::vector<float> values;
    glm::quat previous = glm::normalize(clip.rotation(f0, j));
    for (const int f : frames) {
      glm::quat q = glm::normalize(clip.rotation(f, j));
      if (glm::dot(q, previous) < 0.0f) q = -q;
      previous = q;
      values.insert(values.end(), {q.x, q.y, q.z, q.w});
    }
    out.push_back({j, "rotation", pack.floats(values, 4, TINYGLTF_TYPE_VEC4, 0, false)});
  }
  return out;
}

void addCharacterChannels(tinygltf::Animation& anim, GltfPacker& pack, int input, const Skeleton& s, const MotionClip& clip, int firstJointNode,
                          const std::vector<int>& frames) {
  for (const GltfChannelOutput& c : addCharacterChannelOutputs(pack, s, clip, frames)) addLinearChannel(anim, input, c.output, firstJointNode + c.joint, c.path);
}

GltfPacker::GltfPacker(tinygltf::Model& m) : m_(m) {
  if (m_.buffers.empty()) m_.buffers.resize(1);
}

int GltfPacker::view(const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& b = m_.buffers[0].data;
  while (b.size() % 4) b.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = bytes;
  if (target) v.target = target;
  const unsigned char* p = static_cast<const unsigned char*>(data);
  b.insert(b.end(), p, p + bytes);
  m_.bufferViews.push_back(v);
  return static_cast<int>(m_.bufferViews.size()) - 1;
}

int GltfPacker::floats(const std::vector<float>& values, int components, int type, int target, bool minMax) {
  tinygltf::Accessor a;
  a.bufferView = view(values.data(), values.size() * sizeof(float), target);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.count = values.size() / static_cast<std::size_t>(components);
  a.type = type;
  if (minMax) {
    a.minValues.assign(components, std::numeric_limits<double>::infinity());
    a.maxValues.assign(components, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double v = values[i];  // the float32 value, widened exactly
      a.minValues[i % components] = std::min(a.minValues[i % components], v);
      a.maxValues[i % components] = std::max(a.maxValues[i % components], v);
    }
  }
  m_.accessors.push_back(a);
  return static_cast<int>(m_.accessors.size()) - 1;
}

int GltfPacker::integers(const void* data, std::size_t count, std::size_t components, int componentBytes, int componentType, int type,
                         int target) {
  tinygltf::Accessor a;
  a.bufferView = view(data, count * components * static_cast<std::size_t>(componentBytes), target);
  a.componentType = componentType;
  a.count = count;
  a.type = type;
  m_.accessors.push_back(a);
  return static_cast<int>(m_.accessors.size()) - 1;
}

void addLinearChannel(tinygltf::Animation& anim, int input, int output, int node, const std::string& path) {
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel c;
  c.sampler = static_cast<int>(anim.samplers.size()) - 1;
  c.target_node = node;
  c.target_path = path;
  anim.channels.push_back(c);
}

GltfSceneNodes addSceneObjectsUnder(tinygltf::Model& m, GltfPacker& pack, const Scene& scene, int parent, const std::string& prefix,
                                    GltfSceneShare& share) {
  const int sceneIndex = m.defaultScene >= 0 && m.defaultScene < static_cast<int>(m.scenes.size()) ? m.defaultScene : 0;
  return addSceneObjects(m, pack, scene, sceneIndex, parent, prefix, &share);
}

std::vector<GltfSceneOutput> addSceneChannelOutputs(GltfPacker& pack, const Scene& scene, const MotionClip& clip) {
  std::vector<GltfSceneOutput> out;
  const int frames = clip.frameCount();
  for (std::size_t mv = 0; mv < scene.movers.size() && static_cast<int>(mv) < clip.moverCount(); ++mv) {
    std::vector<float> values;
    bool moves = false;
    for (int f = 0; f < frames; ++f) {
      const glm::vec3& t = clip.mover(f, static_cast<int>(mv));
      moves = moves || t != clip.mover(0, static_cast<int>(mv));
      values.insert(values.end(), {t.x, t.y, t.z});
    }
    if (moves) out.push_back({-1, static_cast<int>(mv), pack.floats(values, 3, TINYGLTF_TYPE_VEC3, 0, false)});
  }
  for (std::size_t h = 0; h < scene.hinges.size() && static_cast<int>(h) < clip.hingeCount(); ++h) {
    std::vector<float> values;
    bool moves = false;
    for (int f = 0; f < frames; ++f) {
      const float angle = clip.hinge(f, static_cast<int>(h));
      moves = moves || angle != clip.hinge(0, static_cast<int>(h));
      const glm::quat q = glm::angleAxis(angle, scene.hinges[h].axis);
      values.insert(values.end(), {q.x, q.y, q.z, q.w});
    }
    if (moves) out.push_back({static_cast<int>(h), -1, pack.floats(values, 4, TINYGLTF_TYPE_VEC4, 0, false)});
  }
  return out;
}

void poseSceneNodes(tinygltf::Model& m, const Scene& scene, const MotionClip& clip, const GltfSceneNodes& nodes) {
  for (std::size_t mv = 0; mv < nodes.movers.size() && static_cast<int>(mv) < clip.moverCount(); ++mv) {
    const glm::vec3& t0 = clip.mover(0, static_cast<int>(mv));
    if (t0 != glm::vec3(0.0f)) m.nodes[nodes.movers[mv]].translation = {t0.x, t0.y, t0.z};
  }
  for (std::size_t h = 0; h < nodes.hinges.size() && static_cast<int>(h) < clip.hingeCount(); ++h) {
    const float a0 = clip.hinge(0, static_cast<int>(h));
    if (a0 != 0.0f) m.nodes[nodes.hinges[h]].rotation = quatValues(glm::angleAxis(a0, scene.hinges[h].axis));
  }
}

void addDoorScene(tinygltf::Model& m, const Scene& scene, const MotionClip& clip, tinygltf::Animation& anim) {
  Packer pack(m);
  if (m.scenes.empty()) m.scenes.resize(1);
  const int sceneIndex = m.defaultScene >= 0 && m.defaultScene < static_cast<int>(m.scenes.size()) ? m.defaultScene : 0;
  const SceneNodes hingeNodes = addSceneObjects(m, pack, scene, sceneIndex);
  if (clip.frameCount() < 2) return;
  std::vector<float> times(clip.frameCount());
  for (int f = 0; f < clip.frameCount(); ++f) times[f] = static_cast<float>(static_cast<double>(f) * clip.frameTime());
  const int input = pack.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
  addHingeChannels(m, pack, anim, input, scene, clip, hingeNodes);
}

}  // namespace detail

}  // namespace kine::formats
