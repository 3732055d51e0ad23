#include "formats/gltf.h"

#include <algorithm>
#include <cstring>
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

namespace kine::formats {

namespace {

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;

// Appends raw values to the single buffer, 4-byte aligned, and makes a view and accessor.
class Packer {
 public:
  explicit Packer(tinygltf::Model& m) : m_(m) { m_.buffers.resize(1); }

  int view(const void* data, std::size_t bytes, int target) {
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

  // Float data with `components` per element; min/max from the values as written.
  int floats(const std::vector<float>& values, int components, int type, int target, bool minMax) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = values.size() / components;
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

  template <typename T>
  int integers(const std::vector<T>& values, int componentType, int type, std::size_t components, int target) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(T), target);
    a.componentType = componentType;
    a.count = values.size() / components;
    a.type = type;
    m_.accessors.push_back(a);
    return static_cast<int>(m_.accessors.size()) - 1;
  }

 private:
  tinygltf::Model& m_;
};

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

}  // namespace

GltfBytes gltfBytes(const Skeleton& s, const MotionClip& clip, const Scene* scene, const std::string& fileName,
                    const GltfWriteOptions& o) {
  validateClip(s, clip);
  if (s.jointCount() > 255) throw std::invalid_argument("glTF: expected at most 255 joints, got " + std::to_string(s.jointCount()));
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = o.generator;
  Packer pack(m);
  m.scenes.resize(1);
  m.defaultScene = 0;

  // Skeleton nodes, posed as in the first frame (joints that never move keep that pose).
  const int firstJointNode = 0;
  for (int j = 0; j < s.jointCount(); ++j) {
    tinygltf::Node n;
    n.name = s.name(j);
    const glm::vec3 t = j == 0 ? clip.root_translation[0] : s.restOffset(j);
    n.translation = {t.x, t.y, t.z};
    const glm::quat q = glm::normalize(clip.rotation(0, j));
    n.rotation = quatValues(q);
    m.nodes.push_back(n);
  }
  for (int j = 1; j < s.jointCount(); ++j) m.nodes[firstJointNode + s.parent(j)].children.push_back(firstJointNode + j);
  m.scenes[0].nodes.push_back(firstJointNode);

  // Skin: every joint, inverse bind matrices from the rest pose.
  const Pose rest(s);
  tinygltf::Skin skin;
  skin.name = "body";
  skin.skeleton = firstJointNode;
  std::vector<float> ibm;
  for (int j = 0; j < s.jointCount(); ++j) {
    skin.joints.push_back(firstJointNode + j);
    const glm::mat4 inv = glm::inverse(rest.world[j].matrix());
    ibm.insert(ibm.end(), glm::value_ptr(inv), glm::value_ptr(inv) + 16);
  }
  skin.inverseBindMatrices = pack.floats(ibm, 16, TINYGLTF_TYPE_MAT4, 0, false);
  m.skins.push_back(skin);

  // Body mesh: the body boxes at the rest pose, each vertex bound to its bone.
  {
    std::vector<float> positions, normals, weights;
    std::vector<std::uint8_t> joints;
    for (int j = 0; j < s.jointCount(); ++j) {
      if (s.box(j)) appendBox(*s.box(j), rest.world[j].matrix(), j, positions, normals, &joints, &weights);
    }
    if (!positions.empty()) {
      const int bodyMaterial = material(m, "body", {0.55f, 0.62f, 0.75f, 1.0f}, 0.0, 0.7);
      tinygltf::Primitive p;
      p.attributes["POSITION"] = pack.floats(positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      p.attributes["NORMAL"] = pack.floats(normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      p.attributes["JOINTS_0"] = pack.integers(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 4,
                                               TINYGLTF_TARGET_ARRAY_BUFFER);
      p.attributes["WEIGHTS_0"] = pack.floats(weights, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      p.material = bodyMaterial;
      p.mode = TINYGLTF_MODE_TRIANGLES;
      tinygltf::Mesh mesh;
      mesh.name = "body boxes";
      mesh.primitives.push_back(p);
      m.meshes.push_back(mesh);
      tinygltf::Node n;
      n.name = "body";
      n.mesh = static_cast<int>(m.meshes.size()) - 1;
      n.skin = 0;
      m.nodes.push_back(n);
      m.scenes[0].nodes.push_back(static_cast<int>(m.nodes.size()) - 1);
    }
  }

  // Scene objects: a box mesh each, in its own node; hinged objects under their hinge node.
  std::vector<int> hingeNodes;
  if (scene) {
    for (const SceneHinge& h : scene->hinges) {
      tinygltf::Node n;
      n.name = h.name;
      n.translation = {h.pivot.x, h.pivot.y, h.pivot.z};
      m.nodes.push_back(n);
      hingeNodes.push_back(static_cast<int>(m.nodes.size()) - 1);
      m.scenes[0].nodes.push_back(hingeNodes.back());
    }
    const int wallMaterial = material(m, "wall", {0.85f, 0.84f, 0.80f, 1.0f}, 0.0, 0.9);
    const int doorMaterial = material(m, "door", {0.55f, 0.36f, 0.20f, 1.0f}, 0.0, 0.6);
    const int knobMaterial = material(m, "knob", {0.83f, 0.69f, 0.22f, 1.0f}, 1.0, 0.3);
    for (const SceneObject& obj : scene->objects) {
      // The mesh is the box centred at its node, the node carries the box's pose.
      Obb local = obj.box;
      local.center = glm::vec3(0.0f);
      local.axes = glm::mat3(1.0f);
      std::vector<float> positions, normals;
      appendBox(local, glm::mat4(1.0f), 0, positions, normals, nullptr, nullptr);
      tinygltf::Primitive p;
      p.attributes["POSITION"] = pack.floats(positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      p.attributes["NORMAL"] = pack.floats(normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      p.material = obj.name == "knob" ? knobMaterial : obj.name == "door" ? doorMaterial : wallMaterial;
      p.mode = TINYGLTF_MODE_TRIANGLES;
      tinygltf::Mesh mesh;
      mesh.name = obj.name;
      mesh.primitives.push_back(p);
      m.meshes.push_back(mesh);
      tinygltf::Node n;
      n.name = obj.name;
      n.mesh = static_cast<int>(m.meshes.size()) - 1;
      const glm::vec3 origin = obj.hinge >= 0 ? scene->hinges[obj.hinge].pivot : glm::vec3(0.0f);
      const glm::vec3 t = obj.box.center - origin;
      n.translation = {t.x, t.y, t.z};
      const glm::quat q = glm::normalize(glm::quat_cast(obj.box.axes));
      if (std::fabs(q.w) < 1.0f - 1e-7f) n.rotation = quatValues(q);
      m.nodes.push_back(n);
      const int index = static_cast<int>(m.nodes.size()) - 1;
      if (obj.hinge >= 0) m.nodes[hingeNodes[obj.hinge]].children.push_back(index);
      else m.scenes[0].nodes.push_back(index);
    }
  }

  // Animation: times from 0, strictly increasing; rotations with continuous sign.
  const int frames = clip.frameCount();
  if (frames > 1) {
    tinygltf::Animation anim;
    anim.name = "action";
    std::vector<float> times(frames);
    for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(static_cast<double>(f) * clip.frame_time);
    const int input = pack.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
    auto channel = [&](int node, const char* path, const std::vector<float>& values, int type) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = pack.floats(values, type == TINYGLTF_TYPE_VEC4 ? 4 : 3, type, 0, false);
      sampler.interpolation = "LINEAR";
      anim.samplers.push_back(sampler);
      tinygltf::AnimationChannel c;
      c.sampler = static_cast<int>(anim.samplers.size()) - 1;
      c.target_node = node;
      c.target_path = path;
      anim.channels.push_back(c);
    };
    std::vector<float> root;
    for (int f = 0; f < frames; ++f) root.insert(root.end(), {clip.root_translation[f].x, clip.root_translation[f].y, clip.root_translation[f].z});
    channel(firstJointNode, "translation", root, TINYGLTF_TYPE_VEC3);
    for (int j = 0; j < s.jointCount(); ++j) {
      bool moves = false;
      for (int f = 1; f < frames && !moves; ++f) moves = std::fabs(glm::dot(clip.rotation(f, j), clip.rotation(0, j))) < 1.0f - 1e-7f;
      if (!moves) continue;
      std::vector<float> values;
      glm::quat previous = glm::normalize(clip.rotation(0, j));
      for (int f = 0; f < frames; ++f) {
        glm::quat q = glm::normalize(clip.rotation(f, j));
        if (glm::dot(q, previous) < 0.0f) q = -q;
        previous = q;
        values.insert(values.end(), {q.x, q.y, q.z, q.w});
      }
      channel(firstJointNode + j, "rotation", values, TINYGLTF_TYPE_VEC4);
    }
    if (scene) {
      for (std::size_t h = 0; h < scene->hinges.size() && static_cast<int>(h) < clip.hinge_count; ++h) {
        std::vector<float> values;
        bool moves = false;
        for (int f = 0; f < frames; ++f) {
          const float angle = clip.hinge(f, static_cast<int>(h));
          moves = moves || angle != clip.hinge(0, static_cast<int>(h));
          const glm::quat q = glm::angleAxis(angle, scene->hinges[h].axis);
          values.insert(values.end(), {q.x, q.y, q.z, q.w});
        }
        if (!moves) continue;
        const float a0 = clip.hinge(0, static_cast<int>(h));
        if (a0 != 0.0f) m.nodes[hingeNodes[h]].rotation = quatValues(glm::angleAxis(a0, scene->hinges[h].axis));
        channel(hingeNodes[h], "rotation", values, TINYGLTF_TYPE_VEC4);
      }
    }
    m.animations.push_back(anim);
  }

  GltfBytes out;
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (o.binary) {
    if (!writer.WriteGltfSceneToStream(&m, stream, false, true)) throw std::runtime_error("glTF: tinygltf could not serialise the model");
    out.main = stream.str();
    return out;
  }
  // .gltf: tinygltf embeds buffers in a stream; point the buffer at a .bin beside the file.
  out.bin.assign(m.buffers[0].data.begin(), m.buffers[0].data.end());
  out.bin_name = replaceExtension(baseName(fileName), ".bin");
  m.buffers[0].data.clear();
  if (!writer.WriteGltfSceneToStream(&m, stream, true, false)) throw std::runtime_error("glTF: tinygltf could not serialise the model");
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(stream.str());
  j["buffers"] = nlohmann::ordered_json::array({{{"byteLength", out.bin.size()}, {"uri", out.bin_name}}});
  out.main = j.dump(2) + "\n";
  return out;
}

void writeGltf(const Skeleton& s, const MotionClip& clip, const Scene* scene, const std::string& path, const GltfWriteOptions& o) {
  // Through a symlink, the .bin goes beside the file the JSON lands in, named as it says.
  const std::string target = resolveOutputPath(path);
  const GltfBytes bytes = gltfBytes(s, clip, scene, target, o);
  if (o.binary) return writeFileAtomically(path, bytes.main);
  // The .bin first: a reader never meets a new .gltf without its buffer.
  writeFilesAtomically({{replaceExtension(target, ".bin"), bytes.bin}, {path, bytes.main}});
}

}  // namespace kine::formats

namespace kine::formats {

namespace {

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::mat4 m;
    for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = static_cast<float>(n.matrix[k]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (n.translation.size() == 3) m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) m = m * glm::mat4_cast(glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                                                              static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2])));
  if (n.scale.size() == 3) m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

// Float values of an accessor (dense, not sparse), `components` per element.
std::vector<float> readFloats(const tinygltf::Model& m, int accessor, int components, const std::string& path, const std::string& what) {
  if (accessor < 0 || accessor >= static_cast<int>(m.accessors.size())) throw InputError(path + ": expected an accessor for " + what + ", found none");
  const tinygltf::Accessor& a = m.accessors[accessor];
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.bufferView < 0) {
    throw InputError(path + ": expected float data for " + what + ", found component type " + std::to_string(a.componentType));
  }
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const std::vector<unsigned char>& b = m.buffers[v.buffer].data;
  const std::size_t stride = v.byteStride ? v.byteStride : components * sizeof(float);
  std::vector<float> out(a.count * components);
  for (std::size_t i = 0; i < a.count; ++i) {
    const std::size_t at = v.byteOffset + a.byteOffset + i * stride;
    if (at + components * sizeof(float) > b.size()) throw InputError(path + ": expected " + what + " inside its buffer, found it past the end");
    std::memcpy(&out[i * components], b.data() + at, components * sizeof(float));
  }
  return out;
}

}  // namespace

GltfAnimation readGltf(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) { return true; },
                        nullptr);
  std::string err, warn;
  const bool binary = path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  const bool ok = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) throw InputError(path + ": expected a glTF 2.0 file, found " + (err.empty() ? std::string("one tinygltf could not read") : err));
  if (m.skins.empty() || m.skins[0].joints.empty()) throw InputError(path + ": expected a skin with joints (a skinned skeleton), found none");
  const tinygltf::Skin& skin = m.skins[0];

  std::vector<int> parentNode(m.nodes.size(), -1);
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    for (int c : m.nodes[n].children) parentNode[c] = static_cast<int>(n);
  std::vector<int> jointOfNode(m.nodes.size(), -1);
  for (std::size_t k = 0; k < skin.joints.size(); ++k) jointOfNode[skin.joints[k]] = static_cast<int>(k);
  // The root joint: the one with no joint above it.
  std::vector<int> roots;
  for (std::size_t k = 0; k < skin.joints.size(); ++k) {
    int p = parentNode[skin.joints[k]];
    while (p >= 0 && jointOfNode[p] < 0) p = parentNode[p];
    if (p < 0) roots.push_back(static_cast<int>(k));
  }
  if (roots.size() != 1) throw InputError(path + ": expected one root joint in the skin, found " + std::to_string(roots.size()));
  // Depth first from the root joint through the node children, so a file we wrote reads back
  // in our joint order.
  std::vector<int> order;
  std::vector<int> stack{skin.joints[roots[0]]};
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    if (jointOfNode[node] >= 0) order.push_back(jointOfNode[node]);
    const std::vector<int>& kids = m.nodes[node].children;
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  if (order.size() != skin.joints.size()) {
    throw InputError(path + ": expected every skin joint under the root joint, found " +
                     std::to_string(skin.joints.size() - order.size()) + " elsewhere");
  }
  std::vector<int> index(skin.joints.size());
  for (std::size_t k = 0; k < order.size(); ++k) index[order[k]] = static_cast<int>(k);

  // World transform of a node at its static pose.
  auto worldOf = [&](int node) {
    glm::mat4 w(1.0f);
    for (int n = node; n >= 0; n = parentNode[n]) w = nodeMatrix(m.nodes[n]) * w;
    return w;
  };
  // Bind pose from the inverse bind matrices (else the node pose).
  std::vector<glm::mat4> bind(skin.joints.size());
  if (skin.inverseBindMatrices >= 0) {
    const std::vector<float> ibm = readFloats(m, skin.inverseBindMatrices, 16, path, "the inverse bind matrices");
    for (std::size_t k = 0; k < skin.joints.size(); ++k) bind[k] = glm::inverse(glm::make_mat4(&ibm[k * 16]));
  } else {
    for (std::size_t k = 0; k < skin.joints.size(); ++k) bind[k] = worldOf(skin.joints[k]);
  }
  RawSkeleton raw;
  std::vector<int> jointParent(skin.joints.size(), -1);
  for (int k : order) {
    int p = parentNode[skin.joints[k]];
    while (p >= 0 && jointOfNode[p] < 0) p = parentNode[p];
    jointParent[k] = p < 0 ? -1 : jointOfNode[p];
    const glm::mat4 local = jointParent[k] < 0 ? bind[k] : glm::inverse(bind[jointParent[k]]) * bind[k];
    RawJoint j;
    j.name = m.nodes[skin.joints[k]].name.empty() ? "joint" + std::to_string(k) : m.nodes[skin.joints[k]].name;
    j.parent = jointParent[k] < 0 ? -1 : index[jointParent[k]];
    j.offset = glm::vec3(local[3]);
    j.rest_rotation = glm::normalize(glm::quat_cast(glm::mat3(local)));
    raw.joints.push_back(j);
  }
  GltfAnimation out{buildSkeleton(raw), {}, false};
  const Skeleton& s = out.skeleton;

  // Static local rotations (node pose) and the root's parent transform.
  const int rootNode = skin.joints[order[0]];
  const glm::mat4 aboveRoot = parentNode[rootNode] >= 0 ? worldOf(parentNode[rootNode]) : glm::mat4(1.0f);
  std::vector<glm::quat> staticRotation(s.jointCount());
  std::vector<glm::vec3> staticTranslation(s.jointCount());
  for (int k : order) {
    const glm::mat4 local = nodeMatrix(m.nodes[skin.joints[k]]);
    staticRotation[index[k]] = glm::normalize(glm::quat_cast(glm::mat3(local)));
    staticTranslation[index[k]] = glm::vec3(local[3]);
  }
  std::vector<float> times{0.0f};
  struct Track {
    int joint;
    bool rotation;
    std::vector<float> input, output;
  };
  std::vector<Track> tracks;
  if (!m.animations.empty()) {
    const tinygltf::Animation& anim = m.animations[0];
    for (const tinygltf::AnimationChannel& c : anim.channels) {
      if (c.target_node < 0 || jointOfNode[c.target_node] < 0) continue;
      if (c.target_path != "rotation" && c.target_path != "translation") continue;
      const tinygltf::AnimationSampler& sm = anim.samplers[c.sampler];
      Track t{index[jointOfNode[c.target_node]], c.target_path == "rotation",
              readFloats(m, sm.input, 1, path, "animation times"),
              readFloats(m, sm.output, c.target_path == "rotation" ? 4 : 3, path, "animation values")};
      if (t.input.size() > times.size()) times = t.input;
      tracks.push_back(std::move(t));
    }
    out.animated = !tracks.empty();
  }
  const int frames = static_cast<int>(times.size());
  const float frameTime = frames > 1 ? (times.back() - times.front()) / static_cast<float>(frames - 1) : 1.0f / 30.0f;
  out.clip = makeRestClip(s, frames, frameTime > 0 ? frameTime : 1.0f / 30.0f);
  for (int f = 0; f < frames; ++f) {
    std::vector<glm::quat> rot = staticRotation;
    glm::vec3 rootT = staticTranslation[0];
    for (const Track& t : tracks) {
      const float time = times[f];
      std::size_t k = 0;
      while (k + 1 < t.input.size() && t.input[k + 1] <= time) ++k;
      const std::size_t k1 = std::min(k + 1, t.input.size() - 1);
      const float span = t.input[k1] - t.input[k];
      const float u = span > 0 ? std::clamp((time - t.input[k]) / span, 0.0f, 1.0f) : 0.0f;
      if (t.rotation) {
        const glm::quat a(t.output[k * 4 + 3], t.output[k * 4], t.output[k * 4 + 1], t.output[k * 4 + 2]);
        const glm::quat b(t.output[k1 * 4 + 3], t.output[k1 * 4], t.output[k1 * 4 + 1], t.output[k1 * 4 + 2]);
        rot[t.joint] = glm::normalize(glm::slerp(a, b, u));
      } else if (t.joint == 0) {
        rootT = glm::mix(glm::vec3(t.output[k * 3], t.output[k * 3 + 1], t.output[k * 3 + 2]),
                         glm::vec3(t.output[k1 * 3], t.output[k1 * 3 + 1], t.output[k1 * 3 + 2]), u);
      }
    }
    const glm::quat above = glm::normalize(glm::quat_cast(glm::mat3(aboveRoot)));
    for (int j = 0; j < s.jointCount(); ++j) out.clip.rotation(f, j) = j == 0 ? above * rot[0] : rot[j];
    out.clip.root_translation[f] = glm::vec3(aboveRoot * glm::vec4(rootT, 1.0f));
  }
  return out;
}

}  // namespace kine::formats
