#include "formats/detail/gltf_rig_copy.h"

#include <algorithm>
#include <filesystem>
#include <set>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/detail/gltf_character_keys.h"
#include "formats/detail/gltf_model.h"
#include "formats/detail/gltf_pack.h"
#include "formats/input_error.h"
#include "formats/input_file.h"

namespace kine::formats::detail {

namespace {

namespace fs = std::filesystem;

// An index of the file moved into the model by `map`; -1 stays -1.
int remap(const std::vector<int>& map, int index) { return index >= 0 && index < static_cast<int>(map.size()) ? map[index] : -1; }

std::string lowerExtension(const std::string& uri) {
  std::string e = fs::path(uri).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string mimeOf(const tinygltf::Image& image) {
  if (!image.mimeType.empty()) return image.mimeType;
  if (image.uri.compare(0, 5, "data:") == 0) return image.uri.substr(5, image.uri.find_first_of(";,") - 5);
  const std::string e = lowerExtension(image.uri);
  if (e == ".jpg" || e == ".jpeg") return "image/jpeg";
  if (e == ".webp") return "image/webp";
  if (e == ".ktx2") return "image/ktx2";
  return "image/png";
}

template <class TextureInfo>
void remapTexture(TextureInfo& t, const std::vector<int>& textures) {
  if (t.index >= 0) t.index = remap(textures, t.index);
}

}  // namespace

struct GltfRigCopier::Impl {
  tinygltf::Model& into;
  std::string file;
  tinygltf::Model source;
  std::vector<int> views, accessors, samplers, images, textures, materials;
  std::vector<int> parent;  // of each of the file's nodes
  Impl(tinygltf::Model& m, const std::string& f) : into(m), file(f) {}
};

GltfRigCopier::GltfRigCopier(tinygltf::Model& into, GltfPacker& pack, const std::string& file) : impl_(std::make_unique<Impl>(into, file)) {
  Impl& d = *impl_;
  loadGltfModel(file, d.source, true);
  tinygltf::Model& s = d.source;
  for (const std::string& e : s.extensionsRequired) {
    if (e != "KHR_lights_punctual") throw InputError(file + ": expected a character without required extensions, found '" + e + "' required");
  }
  // What the copies use: the accessors of meshes and skins, and the views of those and of the
  // images; the file's own animations (left out) keep theirs to themselves.
  std::vector<char> usedAccessor(s.accessors.size(), 0), usedView(s.bufferViews.size(), 0);
  const auto useAccessor = [&](int a) {
    if (a >= 0 && a < static_cast<int>(s.accessors.size())) usedAccessor[a] = 1;
  };
  for (const tinygltf::Mesh& mesh : s.meshes) {
    for (const tinygltf::Primitive& p : mesh.primitives) {
      for (const auto& [name, a] : p.attributes) useAccessor(a);
      useAccessor(p.indices);
      for (const auto& target : p.targets) {
        for (const auto& [name, a] : target) useAccessor(a);
      }
    }
  }
  for (const tinygltf::Skin& skin : s.skins) useAccessor(skin.inverseBindMatrices);
  const auto useView = [&](int v) {
    if (v >= 0 && v < static_cast<int>(s.bufferViews.size())) usedView[v] = 1;
  };
  for (std::size_t a = 0; a < s.accessors.size(); ++a) {
    if (!usedAccessor[a]) continue;
    useView(s.accessors[a].bufferView);
    if (s.accessors[a].sparse.isSparse) {
      useView(s.accessors[a].sparse.indices.bufferView);
      useView(s.accessors[a].sparse.values.bufferView);
    }
  }
  for (const tinygltf::Image& im : s.images) useView(im.bufferView);
  // Buffer views: their bytes at the end of buffer 0, stride and target kept.
  for (std::size_t k = 0; k < s.bufferViews.size(); ++k) {
    const tinygltf::BufferView& v = s.bufferViews[k];
    if (!usedView[k]) {
      d.views.push_back(-1);
      continue;
    }
    if (v.buffer < 0 || v.buffer >= static_cast<int>(s.buffers.size()) || v.byteOffset + v.byteLength > s.buffers[v.buffer].data.size()) {
      throw InputError(file + ": expected buffer views inside their buffers, found one that is not");
    }
    const int n = pack.view(s.buffers[v.buffer].data.data() + v.byteOffset, v.byteLength, v.target);
    into.bufferViews[n].byteStride = v.byteStride;
    into.bufferViews[n].name = v.name;
    d.views.push_back(n);
  }
  for (std::size_t k = 0; k < s.accessors.size(); ++k) {
    if (!usedAccessor[k]) {
      d.accessors.push_back(-1);
      continue;
    }
    tinygltf::Accessor a = s.accessors[k];
    a.bufferView = remap(d.views, a.bufferView);
    if (a.sparse.isSparse) {
      a.sparse.indices.bufferView = remap(d.views, a.sparse.indices.bufferView);
      a.sparse.values.bufferView = remap(d.views, a.sparse.values.bufferView);
    }
    into.accessors.push_back(a);
    d.accessors.push_back(static_cast<int>(into.accessors.size()) - 1);
  }
  for (const tinygltf::Sampler& smp : s.samplers) {
    into.samplers.push_back(smp);
    d.samplers.push_back(static_cast<int>(into.samplers.size()) - 1);
  }
  // Images, each once, embedded: a buffer view stays one, a data URI or a file beside the
  // character becomes one (a crowd file stands alone).
  for (std::size_t k = 0; k < s.images.size(); ++k) {
    tinygltf::Image im = s.images[k];
    if (im.bufferView >= 0) {
      im.bufferView = remap(d.views, im.bufferView);
    } else {
      std::string bytes;
      if (im.as_is && !im.image.empty()) {
        bytes.assign(im.image.begin(), im.image.end());
      } else if (!im.uri.empty() && im.uri.compare(0, 5, "data:") != 0) {
        bytes = readGltfExternalFile(file, im.uri, "image " + std::to_string(k) + "'s URI");
      }
      if (bytes.empty()) throw InputError(file + ": expected the bytes of image '" + im.name + "', found none");
      im.mimeType = mimeOf(im);
      im.bufferView = pack.view(bytes.data(), bytes.size(), 0);
    }
    im.uri.clear();
    im.image.clear();
    im.as_is = false;
    into.images.push_back(im);
    d.images.push_back(static_cast<int>(into.images.size()) - 1);
  }
  for (tinygltf::Texture t : s.textures) {
    t.sampler = remap(d.samplers, t.sampler);
    t.source = remap(d.images, t.source);
    into.textures.push_back(t);
    d.textures.push_back(static_cast<int>(into.textures.size()) - 1);
  }
  for (tinygltf::Material mat : s.materials) {
    remapTexture(mat.pbrMetallicRoughness.baseColorTexture, d.textures);
    remapTexture(mat.pbrMetallicRoughness.metallicRoughnessTexture, d.textures);
    remapTexture(mat.normalTexture, d.textures);
    remapTexture(mat.occlusionTexture, d.textures);
    remapTexture(mat.emissiveTexture, d.textures);
    into.materials.push_back(mat);
    d.materials.push_back(static_cast<int>(into.materials.size()) - 1);
  }
  // The extensions its materials and textures use (lights stay out: no node carries one).
  for (const std::string& e : s.extensionsUsed) {
    if (e == "KHR_lights_punctual") continue;
    if (std::find(into.extensionsUsed.begin(), into.extensionsUsed.end(), e) == into.extensionsUsed.end()) into.extensionsUsed.push_back(e);
  }
  d.parent.assign(s.nodes.size(), -1);
  for (std::size_t n = 0; n < s.nodes.size(); ++n) {
    for (int c : s.nodes[n].children) {
      if (c >= 0 && c < static_cast<int>(s.nodes.size())) d.parent[c] = static_cast<int>(n);
    }
  }
}

GltfRigCopier::~GltfRigCopier() = default;
GltfRigCopier::GltfRigCopier(GltfRigCopier&&) noexcept = default;

std::size_t GltfRigCopier::images() const { return impl_->images.size(); }

std::vector<int> GltfRigCopier::addCopy(int scene0, int parent, const std::string& suffix) {
  Impl& d = *impl_;
  const tinygltf::Model& s = d.source;
  tinygltf::Model& m = d.into;
  // The nodes of the file's scene (its roots and everything under them), but not a root that
  // only holds a camera or a light.
  const int scene = s.defaultScene >= 0 && s.defaultScene < static_cast<int>(s.scenes.size()) ? s.defaultScene : 0;
  std::vector<int> roots;
  if (!s.scenes.empty()) roots = s.scenes[scene].nodes;
  else {
    for (std::size_t n = 0; n < s.nodes.size(); ++n) {
      if (d.parent[n] < 0) roots.push_back(static_cast<int>(n));
    }
  }
  std::vector<int> order;  // parents before children
  std::vector<char> seen(s.nodes.size(), 0);
  for (int r : roots) {
    if (r < 0 || r >= static_cast<int>(s.nodes.size())) continue;
    const tinygltf::Node& node = s.nodes[r];
    if (node.mesh < 0 && node.children.empty() && (node.camera >= 0 || !node.extensions.empty())) continue;
    std::vector<int> stack = {r};
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      if (n < 0 || n >= static_cast<int>(s.nodes.size()) || seen[n]) continue;
      seen[n] = 1;
      order.push_back(n);
      for (auto it = s.nodes[n].children.rbegin(); it != s.nodes[n].children.rend(); ++it) stack.push_back(*it);
    }
  }
  std::vector<int> nodes(s.nodes.size(), -1);
  for (int n : order) {
    m.nodes.emplace_back();
    nodes[n] = static_cast<int>(m.nodes.size()) - 1;
  }
  // Meshes and skins of this copy: a mesh object and a skin per copy over the shared data, so
  // that readers that bind a mesh to one skin (Assimp) keep the copies apart.
  std::vector<int> meshes(s.meshes.size(), -1), skins(s.skins.size(), -1);
  for (int n : order) {
    const tinygltf::Node& from = s.nodes[n];
    if (from.mesh >= 0 && from.mesh < static_cast<int>(s.meshes.size()) && meshes[from.mesh] < 0) {
      tinygltf::Mesh mesh = s.meshes[from.mesh];
      mesh.name += suffix;
      for (tinygltf::Primitive& p : mesh.primitives) {
        for (auto& [name, accessor] : p.attributes) accessor = remap(d.accessors, accessor);
        p.indices = remap(d.accessors, p.indices);
        p.material = remap(d.materials, p.material);
        for (auto& target : p.targets) {
          for (auto& [name, accessor] : target) accessor = remap(d.accessors, accessor);
        }
      }
      m.meshes.push_back(mesh);
      meshes[from.mesh] = static_cast<int>(m.meshes.size()) - 1;
    }
    if (from.skin >= 0 && from.skin < static_cast<int>(s.skins.size()) && skins[from.skin] < 0) {
      tinygltf::Skin skin = s.skins[from.skin];
      skin.name += suffix;
      skin.inverseBindMatrices = remap(d.accessors, skin.inverseBindMatrices);
      for (int& j : skin.joints) {
        j = remap(nodes, j);
        if (j < 0) throw InputError(d.file + ": expected the joints of skin '" + s.skins[from.skin].name + "' in the scene, found one outside it");
      }
      skin.skeleton = remap(nodes, skin.skeleton);
      m.skins.push_back(skin);
      skins[from.skin] = static_cast<int>(m.skins.size()) - 1;
    }
  }
  for (int n : order) {
    const tinygltf::Node& from = s.nodes[n];
    tinygltf::Node& to = m.nodes[nodes[n]];
    to.name = from.name + suffix;
    to.translation = from.translation;
    to.rotation = from.rotation;
    to.scale = from.scale;
    to.matrix = from.matrix;
    to.weights = from.weights;
    to.extras = from.extras;
    to.mesh = from.mesh >= 0 ? remap(meshes, from.mesh) : -1;
    to.skin = from.skin >= 0 ? remap(skins, from.skin) : -1;
    for (int c : from.children) {
      if (remap(nodes, c) >= 0) to.children.push_back(remap(nodes, c));
    }
  }
  // Roots of the copy under `parent`, but a skinned mesh node at a root of the scene: glTF
  // ignores its transform (its joints place it), and the validator wants it there.
  for (int n : order) {
    if (d.parent[n] >= 0 && nodes[d.parent[n]] >= 0) continue;
    const bool skinnedLeaf = s.nodes[n].skin >= 0 && s.nodes[n].children.empty();
    if (skinnedLeaf) m.scenes[scene0].nodes.push_back(nodes[n]);
    else m.nodes[parent].children.push_back(nodes[n]);
  }
  return nodes;
}

std::vector<GltfNodeKeys> GltfRigCopier::keys(const GltfAnimation& rig, const MotionClip& clip) const {
  return characterNodeKeys(impl_->source, impl_->file, rig, clip);
}

}  // namespace kine::formats::detail
