// GltfScenePose: a glTF's meshes checked and flattened once (positions, joint influences,
// triangle corners and colours per mesh instance), posed per call from the node tree.
#include "formats/gltf_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

namespace kine::formats {

namespace {

using detail::GltfReader;

constexpr std::size_t kMaxPosedVertices = 3 * kMaxPosedTriangles;

float srgbToLinear(unsigned char c) {
  const float x = static_cast<float>(c) / 255.0f;
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

// The triangles of a primitive as vertex indices, by its mode (glTF 2.0, 3.7.2.1).
void appendTriangles(int mode, const std::vector<std::uint32_t>& v, std::vector<std::uint32_t>& out) {
  const std::size_t n = v.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (std::size_t i = 0; i + 2 < n; i += 3) out.insert(out.end(), {v[i], v[i + 1], v[i + 2]});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 0; i + 2 < n; ++i) {
      if (i % 2 == 0) out.insert(out.end(), {v[i], v[i + 1], v[i + 2]});
      else out.insert(out.end(), {v[i + 1], v[i], v[i + 2]});
    }
  } else {  // fan
    for (std::size_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {v[i], v[i + 1], v[0]});
  }
}

std::size_t trianglesOf(int mode, std::size_t n) {
  if (mode == TINYGLTF_MODE_TRIANGLES) return n / 3;
  return n >= 3 ? n - 2 : 0;
}

}  // namespace

struct GltfScenePose::Impl {
  struct Skin {
    std::vector<int> joint_nodes;
    std::vector<glm::dmat4> inverse_bind;
    std::size_t first_matrix = 0;  // into skin_matrices
  };
  struct Influence {
    std::uint32_t matrix[4] = {0, 0, 0, 0};  // into skin_matrices
    float weight[4] = {1, 0, 0, 0};
  };
  struct Part {  // one primitive of one node
    int node = -1;
    bool skinned = false;
    std::size_t first_vertex = 0, vertex_count = 0;  // positions (and influences when skinned)
    std::size_t first_triangle = 0, triangle_count = 0;
  };

  std::vector<std::string> names;
  detail::NodeTree tree;
  detail::NodeAnimator animator;
  double start = 0, duration = 0;
  std::vector<Skin> skins;
  std::vector<Part> parts;
  std::vector<glm::vec3> positions;     // mesh space, every part's vertices in turn
  std::vector<Influence> influences;    // parallel to positions (rigid parts: unused)
  std::vector<std::uint32_t> corners;   // 3 per triangle, into positions
  std::vector<glm::vec3> colours;       // per triangle

  // Working space of trianglesAt.
  mutable std::vector<glm::dmat4> local, world;
  mutable std::vector<detail::NodeAnimator::Trs> trs;
  mutable std::vector<glm::mat4> skin_matrices;
  mutable std::vector<glm::vec3> posed;

  void load(const std::string& path, const GltfPoseOptions& options);

 private:
  struct Loader;
};

namespace {

// The scene's nodes: its roots (the default scene's, scene 0's, or every root node of a file
// without scenes) and everything under them, each once, depth first.
std::vector<int> sceneNodesOf(const tinygltf::Model& m, const GltfReader& r, const detail::NodeTree& tree) {
  const int nodeCount = tree.nodeCount();
  std::vector<int> roots;
  if (m.scenes.empty()) {
    for (int n = 0; n < nodeCount; ++n) {
      if (tree.parent[n] < 0) roots.push_back(n);
    }
  } else {
    const int scene = m.defaultScene >= 0 ? m.defaultScene : 0;
    if (scene >= static_cast<int>(m.scenes.size())) r.fail("expected a default scene below " + std::to_string(m.scenes.size()) + ", found " + std::to_string(scene));
    for (int n : m.scenes[scene].nodes) {
      if (n < 0 || n >= nodeCount) r.fail("expected node indices below " + std::to_string(nodeCount) + " in scene " + std::to_string(scene) + ", found " + std::to_string(n));
      roots.push_back(n);
    }
  }
  std::vector<int> sceneNodes;
  std::vector<bool> seen(nodeCount, false);
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (seen[n]) continue;
    seen[n] = true;
    sceneNodes.push_back(n);
    const std::vector<int>& kids = m.nodes[n].children;
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  return sceneNodes;
}

// How a primitive's triangles are coloured: baseColorFactor x COLOR_0 x the texture at the centroid UV.
struct Colouring {
  glm::vec3 factor{1.0f};
  const tinygltf::Image* image = nullptr;  // an image that decoded to 8-bit RGBA, else none
  int tex_coord = 0;
  std::vector<float> vertex_colours, uvs;
  int colour_width = 0;  // 3 or 4 with COLOR_0, else 0
};

}  // namespace

// One load: the file, and what the primitives read so far share (skins in use, totals).
struct GltfScenePose::Impl::Loader {
  Loader(Impl& impl, const tinygltf::Model& model, const GltfReader& reader) : out(impl), m(model), r(reader), skin_slot(model.skins.size(), -1) {}

  Impl& out;
  const tinygltf::Model& m;
  const GltfReader& r;
  std::vector<int> skin_slot;  // per skin of the file: its index in out.skins, -1 until used
  std::size_t matrices = 0;
  std::size_t triangle_total = 0;
  std::vector<std::uint32_t> vertex_list, triangle_corners;

  int capped(int accessor, const std::string& what) const;
  int useSkin(int k);
  void addPrimitive(int n, std::size_t pi);
  void needVertices(std::size_t have, std::size_t vertexCount, const std::string& what, const std::string& where) const;
  void addInfluences(const tinygltf::Node& node, int jointsAccessor, int weightsAccessor, Part& part, const std::string& where);
  Colouring colouring(const tinygltf::Primitive& prim, const std::string& where) const;
  void addTriangles(int mode, std::size_t triangles, const Colouring& paint, const Part& part);
};

// An accessor of vertex data within the vertex cap before it is read (one without a buffer
// view reads as zeros, so its count alone would size the allocation).
int GltfScenePose::Impl::Loader::capped(int accessor, const std::string& what) const {
  r.componentsOf(accessor, what);
  if (m.accessors[accessor].count > kMaxPosedVertices) {
    r.fail("expected at most " + std::to_string(kMaxPosedVertices) + " elements in " + what + " (accessor " + std::to_string(accessor) + "), found " +
           std::to_string(m.accessors[accessor].count));
  }
  return accessor;
}

// Skins as meshes of the scene use them: joint nodes and inverse bind matrices.
int GltfScenePose::Impl::Loader::useSkin(int k) {
  if (skin_slot[k] >= 0) return skin_slot[k];
  const tinygltf::Skin& sk = m.skins[k];
  Skin s;
  s.joint_nodes = sk.joints;
  s.inverse_bind.assign(sk.joints.size(), glm::dmat4(1.0));
  if (sk.inverseBindMatrices >= 0) {
    const std::vector<float> ibm = r.floats(capped(sk.inverseBindMatrices, "the inverse bind matrices of skin " + std::to_string(k)), 16, "the inverse bind matrices of skin " + std::to_string(k));
    if (ibm.size() < sk.joints.size() * 16) {
      r.fail("expected " + std::to_string(sk.joints.size()) + " inverse bind matrices in skin " + std::to_string(k) + ", found " + std::to_string(ibm.size() / 16));
    }
    for (std::size_t j = 0; j < sk.joints.size(); ++j) s.inverse_bind[j] = glm::dmat4(glm::make_mat4(&ibm[j * 16]));
  }
  s.first_matrix = matrices;
  matrices += sk.joints.size();
  skin_slot[k] = static_cast<int>(out.skins.size());
  out.skins.push_back(std::move(s));
  return skin_slot[k];
}

void GltfScenePose::Impl::Loader::needVertices(std::size_t have, std::size_t vertexCount, const std::string& what, const std::string& where) const {
  if (have < vertexCount) r.fail("expected " + std::to_string(vertexCount) + " values of " + what + " in " + where + " (one per position), found " + std::to_string(have));
}

// Primitive `pi` of node n's mesh: its positions, influences, triangles and their colours.
void GltfScenePose::Impl::Loader::addPrimitive(int n, std::size_t pi) {
  const tinygltf::Node& node = m.nodes[n];
  const tinygltf::Primitive& prim = m.meshes[node.mesh].primitives[pi];
  const std::string where = "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(pi);
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode > TINYGLTF_MODE_TRIANGLE_FAN) r.fail("expected a primitive mode from 0 to 6 in " + where + ", found " + std::to_string(mode));
  if (mode < TINYGLTF_MODE_TRIANGLES) return;  // points and lines
  auto attribute = [&](const std::string& name) {
    const auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  const int positionAccessor = attribute("POSITION");
  if (positionAccessor < 0) return;
  const std::vector<float> pos = r.floats(capped(positionAccessor, where + " POSITION"), 3, where + " POSITION");
  const std::size_t vertexCount = pos.size() / 3;
  if (prim.indices >= 0) {
    vertex_list = r.unsignedInts(capped(prim.indices, where + " indices"), 1, where + " indices");
    for (std::size_t i = 0; i < vertex_list.size(); ++i) {
      if (vertex_list[i] >= vertexCount) {
        r.fail("expected indices below the " + std::to_string(vertexCount) + " positions in " + where + ", found " + std::to_string(vertex_list[i]) + " at element " + std::to_string(i));
      }
    }
  } else {
    vertex_list.resize(vertexCount);
    for (std::size_t i = 0; i < vertexCount; ++i) vertex_list[i] = static_cast<std::uint32_t>(i);
  }
  const std::size_t triangles = trianglesOf(mode, vertex_list.size());
  if (triangles == 0) return;
  if (triangle_total + triangles > kMaxPosedTriangles || out.positions.size() + vertexCount > kMaxPosedVertices) {
    r.fail("expected at most " + std::to_string(kMaxPosedTriangles) + " triangles (and " + std::to_string(kMaxPosedVertices) +
           " vertices) over the scene's meshes, found more at node " + std::to_string(n) + " " + where);
  }

  Part part;
  part.node = n;
  part.first_vertex = out.positions.size();
  part.vertex_count = vertexCount;
  part.first_triangle = triangle_total;
  part.triangle_count = triangles;
  for (std::size_t v = 0; v < vertexCount; ++v) out.positions.emplace_back(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);

  // Skinning: JOINTS_0 / WEIGHTS_0 on a node with a skin (else the node places it).
  out.influences.resize(out.positions.size());
  addInfluences(node, attribute("JOINTS_0"), attribute("WEIGHTS_0"), part, where);

  Colouring colour = colouring(prim, where);
  const int colourAccessor = attribute("COLOR_0");
  if (colourAccessor >= 0) {
    colour.colour_width = r.componentsOf(colourAccessor, where + " COLOR_0");
    if (colour.colour_width != 3 && colour.colour_width != 4) r.fail("expected a VEC3 or VEC4 COLOR_0 in " + where + ", found " + std::to_string(colour.colour_width) + " components");
    colour.vertex_colours = r.floats(capped(colourAccessor, where + " COLOR_0"), colour.colour_width, where + " COLOR_0");
    needVertices(colour.vertex_colours.size() / colour.colour_width, vertexCount, "COLOR_0", where);
  }
  const std::string texCoord = "TEXCOORD_" + std::to_string(colour.tex_coord);
  const int uvAccessor = colour.image ? attribute(texCoord) : -1;
  if (uvAccessor >= 0) {
    colour.uvs = r.floats(capped(uvAccessor, where + " " + texCoord), 2, where + " " + texCoord);
    needVertices(colour.uvs.size() / 2, vertexCount, texCoord, where);
  }
  addTriangles(mode, triangles, colour, part);
  triangle_total += triangles;
  out.parts.push_back(part);
}

void GltfScenePose::Impl::Loader::addInfluences(const tinygltf::Node& node, int jointsAccessor, int weightsAccessor, Part& part, const std::string& where) {
  if (node.skin < 0 || jointsAccessor < 0 || weightsAccessor < 0) return;
  const std::size_t vertexCount = part.vertex_count;
  const Skin& skin = out.skins[static_cast<std::size_t>(useSkin(node.skin))];
  const std::vector<std::uint32_t> joints = r.unsignedInts(capped(jointsAccessor, where + " JOINTS_0"), 4, where + " JOINTS_0");
  const std::vector<float> weights = r.floats(capped(weightsAccessor, where + " WEIGHTS_0"), 4, where + " WEIGHTS_0");
  needVertices(joints.size() / 4, vertexCount, "JOINTS_0", where);
  needVertices(weights.size() / 4, vertexCount, "WEIGHTS_0", where);
  const std::size_t jointCount = skin.joint_nodes.size();
  for (std::size_t v = 0; v < vertexCount; ++v) {
    Influence& in = out.influences[part.first_vertex + v];
    float sum = 0;
    for (int c = 0; c < 4; ++c) {
      std::uint32_t j = joints[4 * v + c];
      float w = weights[4 * v + c];
      if (w < 0) r.fail("expected weights of at least 0 in " + where + " WEIGHTS_0, found " + std::to_string(w) + " at element " + std::to_string(v));
      if (j >= jointCount) {
        // A joint slot past the skin only matters if it carries weight.
        if (w > 0) {
          r.fail("expected joint indices below the " + std::to_string(jointCount) + " joints of skin " + std::to_string(node.skin) + " in " + where +
                 " JOINTS_0, found " + std::to_string(j) + " at element " + std::to_string(v));
        }
        j = 0;
      }
      in.matrix[c] = static_cast<std::uint32_t>(skin.first_matrix + j);
      in.weight[c] = w;
      sum += w;
    }
    // Weights renormalised; none at all binds to the first slot (as three.js does).
    if (sum > 0) {
      for (float& w : in.weight) w /= sum;
    } else {
      in.weight[0] = 1;
      in.weight[1] = in.weight[2] = in.weight[3] = 0;
    }
  }
  part.skinned = true;
}

// The primitive's material: its baseColorFactor and base colour texture (checked).
Colouring GltfScenePose::Impl::Loader::colouring(const tinygltf::Primitive& prim, const std::string& where) const {
  Colouring result;
  if (prim.material >= static_cast<int>(m.materials.size())) r.fail("expected a material index below " + std::to_string(m.materials.size()) + " in " + where + ", found " + std::to_string(prim.material));
  if (prim.material < 0) return result;
  const tinygltf::PbrMetallicRoughness& pbr = m.materials[prim.material].pbrMetallicRoughness;
  const std::vector<double>& f = pbr.baseColorFactor;
  if (f.size() != 4) r.fail("expected 4 numbers in material " + std::to_string(prim.material) + "'s baseColorFactor, found " + std::to_string(f.size()));
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(f[c])) r.fail("expected finite numbers in material " + std::to_string(prim.material) + "'s baseColorFactor, found " + std::to_string(f[c]));
    result.factor[c] = static_cast<float>(std::clamp(f[c], 0.0, 1.0));
  }
  const int texture = pbr.baseColorTexture.index;
  if (texture >= static_cast<int>(m.textures.size())) r.fail("expected a texture index below " + std::to_string(m.textures.size()) + " in material " + std::to_string(prim.material) + ", found " + std::to_string(texture));
  if (texture < 0) return result;
  const int source = m.textures[texture].source;
  if (source >= static_cast<int>(m.images.size())) r.fail("expected an image index below " + std::to_string(m.images.size()) + " in texture " + std::to_string(texture) + ", found " + std::to_string(source));
  if (source >= 0) {
    const tinygltf::Image& im = m.images[source];
    if (im.width > 0 && im.height > 0 && im.component == 4 && im.bits == 8 &&
        im.image.size() == static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 4) {
      result.image = &im;
    }
  }
  result.tex_coord = pbr.baseColorTexture.texCoord;
  if (result.tex_coord < 0 || result.tex_coord > 31) r.fail("expected a texCoord from 0 to 31 in material " + std::to_string(prim.material) + ", found " + std::to_string(result.tex_coord));
  return result;
}

// The primitive's triangles (vertex_list by its mode): their corners and colours.
void GltfScenePose::Impl::Loader::addTriangles(int mode, std::size_t triangles, const Colouring& paint, const Part& part) {
  const tinygltf::Image* image = paint.image;
  const int colourWidth = paint.colour_width;
  const std::vector<float>& vertexColours = paint.vertex_colours;
  const std::vector<float>& uvs = paint.uvs;
  triangle_corners.clear();
  appendTriangles(mode, vertex_list, triangle_corners);
  for (std::size_t t = 0; t < triangles; ++t) {
    const std::uint32_t* c = &triangle_corners[3 * t];
    glm::vec3 colour = paint.factor;
    if (colourWidth > 0) {
      glm::vec3 mean(0.0f);
      for (int k = 0; k < 3; ++k) {
        for (int ch = 0; ch < 3; ++ch) mean[ch] += vertexColours[static_cast<std::size_t>(c[k]) * colourWidth + ch] / 3.0f;
      }
      colour *= glm::clamp(mean, 0.0f, 1.0f);
    }
    if (image) {
      double u = 0, v = 0;  // a missing TEXCOORD reads as (0, 0), as in three.js
      if (!uvs.empty()) {
        for (int k = 0; k < 3; ++k) {
          u += uvs[2 * static_cast<std::size_t>(c[k])] / 3.0;
          v += uvs[2 * static_cast<std::size_t>(c[k]) + 1] / 3.0;
        }
      }
      u -= std::floor(u);
      v -= std::floor(v);
      const int x = std::clamp(static_cast<int>(u * image->width), 0, image->width - 1);
      const int y = std::clamp(static_cast<int>(v * image->height), 0, image->height - 1);
      const unsigned char* texel = &image->image[(static_cast<std::size_t>(y) * image->width + x) * 4];
      colour *= glm::vec3(srgbToLinear(texel[0]), srgbToLinear(texel[1]), srgbToLinear(texel[2]));
    }
    out.colours.push_back(colour);
    for (int k = 0; k < 3; ++k) out.corners.push_back(static_cast<std::uint32_t>(part.first_vertex + c[k]));
  }
}

void GltfScenePose::Impl::load(const std::string& path, const GltfPoseOptions& options) {
  tinygltf::Model m;
  detail::loadGltfModel(path, m, detail::GltfImages::kDecodeRgba8);
  const GltfReader r(m, path);
  tree = detail::checkedNodeTree(r);
  detail::checkSkins(r);
  const int nodeCount = tree.nodeCount();
  names.resize(nodeCount);
  for (int n = 0; n < nodeCount; ++n) names[n] = m.nodes[n].name;
  const std::vector<int> sceneNodes = sceneNodesOf(m, r, tree);

  const int animation = detail::chosenAnimation(r, options.animation, options.animation_name);
  if (animation >= 0) animator = detail::NodeAnimator(m, detail::readChannels(r, animation));
  start = animator.startTime();
  duration = animator.endTime() - animator.startTime();

  Loader loader(*this, m, r);
  for (int n : sceneNodes) {
    const tinygltf::Node& node = m.nodes[n];
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(m.meshes.size())) r.fail("expected a mesh index below " + std::to_string(m.meshes.size()) + " in node " + std::to_string(n) + ", found " + std::to_string(node.mesh));
    if (node.skin >= static_cast<int>(m.skins.size())) r.fail("expected a skin index below " + std::to_string(m.skins.size()) + " in node " + std::to_string(n) + ", found " + std::to_string(node.skin));
    for (std::size_t pi = 0; pi < m.meshes[node.mesh].primitives.size(); ++pi) loader.addPrimitive(n, pi);
  }
  influences.resize(positions.size());
  local = tree.static_local;
  tree.worlds(local, world);
  skin_matrices.resize(loader.matrices);
  posed.resize(positions.size());
}

GltfScenePose::GltfScenePose(const std::string& path, const GltfPoseOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->load(path, options);
}
GltfScenePose::~GltfScenePose() = default;
GltfScenePose::GltfScenePose(GltfScenePose&&) noexcept = default;
GltfScenePose& GltfScenePose::operator=(GltfScenePose&&) noexcept = default;

double GltfScenePose::startTime() const { return impl_->start; }
double GltfScenePose::duration() const { return impl_->duration; }
std::size_t GltfScenePose::triangleCount() const { return impl_->colours.size(); }

const std::string& GltfScenePose::nodeName(int node) const {
  static const std::string kNone;
  return node >= 0 && node < static_cast<int>(impl_->names.size()) ? impl_->names[node] : kNone;
}

void GltfScenePose::trianglesAt(double t, std::vector<PosedTriangle>& out) const {
  const Impl& d = *impl_;
  if (d.animator.animated()) {
    d.animator.localsAt(t, d.tree.static_local, d.local, d.trs);
    d.tree.worlds(d.local, d.world);
  }
  for (const Impl::Skin& s : d.skins) {
    for (std::size_t j = 0; j < s.joint_nodes.size(); ++j) d.skin_matrices[s.first_matrix + j] = glm::mat4(d.world[s.joint_nodes[j]] * s.inverse_bind[j]);
  }
  out.resize(d.colours.size());
  for (const Impl::Part& part : d.parts) {
    const std::size_t end = part.first_vertex + part.vertex_count;
    bool mirrored = false;
    if (part.skinned) {
      for (std::size_t v = part.first_vertex; v < end; ++v) {
        const Impl::Influence& in = d.influences[v];
        const glm::vec4 p(d.positions[v], 1.0f);
        glm::vec3 sum(0.0f);
        for (int c = 0; c < 4; ++c) {
          if (in.weight[c] != 0.0f) sum += in.weight[c] * glm::vec3(d.skin_matrices[in.matrix[c]] * p);
        }
        d.posed[v] = sum;
      }
    } else {
      const glm::dmat4& w = d.world[part.node];
      mirrored = glm::determinant(glm::dmat3(w)) < 0;
      const glm::mat4 m(w);
      for (std::size_t v = part.first_vertex; v < end; ++v) d.posed[v] = glm::vec3(m * glm::vec4(d.positions[v], 1.0f));
    }
    for (std::size_t k = part.first_triangle; k < part.first_triangle + part.triangle_count; ++k) {
      PosedTriangle& tri = out[k];
      const std::uint32_t* c = &d.corners[3 * k];
      tri.p[0] = d.posed[c[0]];
      tri.p[1] = d.posed[mirrored ? c[2] : c[1]];
      tri.p[2] = d.posed[mirrored ? c[1] : c[2]];
      tri.colour = d.colours[k];
      tri.node = part.node;
    }
  }
}

}  // namespace kine::formats
