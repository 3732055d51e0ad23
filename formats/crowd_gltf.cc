#include "formats/crowd_gltf.h"

#include <map>
#include <utility>
#include <stdexcept>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/atomic_file.h"
#include "formats/detail/gltf_body.h"
#include "formats/detail/gltf_character_keys.h"
#include "formats/detail/gltf_model.h"
#include "formats/detail/gltf_pack.h"
#include "formats/detail/gltf_rig_copy.h"
#include "formats/detail/gltf_scene.h"

namespace kine::formats {

namespace {

// Body colours that tell neighbours apart, cycled by place.
const glm::vec4 kPalette[] = {{0.55f, 0.62f, 0.75f, 1.0f}, {0.78f, 0.52f, 0.42f, 1.0f}, {0.48f, 0.70f, 0.50f, 1.0f},
                              {0.80f, 0.72f, 0.40f, 1.0f}, {0.62f, 0.50f, 0.75f, 1.0f}, {0.42f, 0.68f, 0.72f, 1.0f},
                              {0.75f, 0.50f, 0.62f, 1.0f}, {0.60f, 0.60f, 0.58f, 1.0f}};

std::string numbered(std::size_t k) {
  const std::string n = std::to_string(k + 1);
  return n.size() < 2 ? "0" + n : n;  // 01, 02, ..., 10, ...
}

}  // namespace

bool gltfCharacterHasMesh(const std::string& file) {
  tinygltf::Model m;
  detail::loadGltfModel(file, m, false);
  const int scene = m.defaultScene >= 0 && m.defaultScene < static_cast<int>(m.scenes.size()) ? m.defaultScene : 0;
  std::vector<int> stack = m.scenes.empty() ? std::vector<int>() : m.scenes[scene].nodes;
  std::vector<char> seen(m.nodes.size(), 0);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n < 0 || n >= static_cast<int>(m.nodes.size()) || seen[n]) continue;
    seen[n] = 1;
    if (m.nodes[n].mesh >= 0 && m.nodes[n].mesh < static_cast<int>(m.meshes.size())) return true;
    stack.insert(stack.end(), m.nodes[n].children.begin(), m.nodes[n].children.end());
  }
  return false;
}

GltfBytes crowdGltfBytes(const std::vector<CrowdMember>& crowd, const std::string& fileName, const GltfWriteOptions& o) {
  checkCrowd(crowd);
  for (const CrowdMember& c : crowd) {
    if (c.skeleton->jointCount() > 255) throw std::invalid_argument("glTF: expected at most 255 joints, got " + std::to_string(c.skeleton->jointCount()));
  }
  const CrowdSharing sharing = crowdSharing(crowd);
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = o.generator;
  detail::GltfPacker pack(m);
  m.scenes.resize(1);
  m.scenes[0].name = "crowd";
  m.defaultScene = 0;

  // Characters: the first member of each skeleton writes its mesh and inverse bind matrices,
  // the others use them. Each member has its own nodes, skin and mesh object.
  constexpr std::size_t kColours = sizeof kPalette / sizeof kPalette[0];
  std::vector<int> colourMaterial(kColours, -1);
  std::vector<detail::GltfCharacterData> characterData(sharing.first_member_of_character.size());
  std::vector<int> firstJoints;
  std::vector<detail::GltfSceneNodes> sceneNodes(crowd.size());
  std::map<const CrowdRig*, detail::GltfRigCopier> rigCopiers;
  std::vector<std::vector<int>> rigNodes(crowd.size());  // a rig member's node for each of its file's nodes
  detail::GltfSceneShare sceneShare;
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    const CrowdMember& c = crowd[k];
    const std::string n = numbered(k);
    tinygltf::Node place;
    place.name = "crowd " + n + ": " + c.label;
    if (c.place != glm::vec3(0.0f)) place.translation = {c.place.x, c.place.y, c.place.z};
    m.nodes.push_back(place);
    const int placeNode = static_cast<int>(m.nodes.size()) - 1;
    m.scenes[0].nodes.push_back(placeNode);
    if (c.rig) {
      // The user's character: its file's data once, its nodes, meshes and skins per member.
      auto copier = rigCopiers.find(c.rig);
      if (copier == rigCopiers.end()) copier = rigCopiers.emplace(c.rig, detail::GltfRigCopier(m, pack, c.rig->file)).first;
      rigNodes[k] = copier->second.addCopy(0, placeNode, "_" + n);
      firstJoints.push_back(-1);
    } else {
      const int character = sharing.character_of[k];
      const bool first = sharing.first_member_of_character[character] == static_cast<int>(k);
      int& colour = colourMaterial[k % kColours];
      if (colour < 0) colour = detail::addMaterial(m, "body " + std::to_string(k % kColours + 1), kPalette[k % kColours], 0.0, 0.7);
      detail::GltfCharacterStyle style;
      style.parent = placeNode;
      style.joint_names = crowdJointNames(c);
      style.skin_name = "body " + n;
      style.mesh_name = "body boxes " + n;
      style.body_node_name = "body " + n;
      style.material = colour;
      style.shared = first ? nullptr : &characterData[character];
      const detail::GltfCharacterNodes nodes = detail::addCharacter(m, pack, *c.skeleton, *c.clip, style);
      if (first) characterData[character] = nodes.data;
      firstJoints.push_back(nodes.first_joint);
    }
    // Its scene under its place: the wall, the door on its hinge and the knob, posed as at its
    // first frame (box meshes shared by size).
    if (c.scene) {
      sceneNodes[k] = detail::addSceneObjectsUnder(m, pack, *c.scene, placeNode, c.root_name + " ", sceneShare);
      detail::poseSceneNodes(m, *c.scene, *c.clip, sceneNodes[k]);
    }
  }

  // One animation: each variant's key values written once, at its clip's frames; each member's
  // channels take them at key times from its offset on (glTF holds a channel's first value
  // before its first time and its last after its last, so a member waits in its first pose and
  // ends in its last). Key times are shared by members of one offset and length.
  const int frames = crowdFrameCount(crowd);
  if (frames > 1) {
    tinygltf::Animation anim;
    anim.name = "crowd";
    const double frameTime = crowd[0].clip->frameTime();
    std::vector<std::vector<detail::GltfChannelOutput>> variantOutputs(sharing.first_member_of_variant.size());
    std::vector<std::vector<detail::GltfSceneOutput>> variantSceneOutputs(sharing.first_member_of_variant.size());
    std::map<std::pair<int, int>, int> timesOf;  // (offset, frames) -> accessor
    for (std::size_t k = 0; k < crowd.size(); ++k) {
      const CrowdMember& c = crowd[k];
      const int length = c.clip->frameCount();
      if (length < 2) continue;  // a still pose: its nodes hold it
      const int variant = sharing.variant_of[k];
      if (sharing.first_member_of_variant[variant] == static_cast<int>(k)) {
        std::vector<int> keyFrames(static_cast<std::size_t>(length));
        for (int f = 0; f < length; ++f) keyFrames[f] = f;
        if (c.rig) {
          for (const detail::GltfNodeKeys& keys : rigCopiers.at(c.rig).keys(c.rig->character, *c.rig_clip)) {
            if (keys.moves) variantOutputs[variant].push_back({keys.node, "translation", pack.floats(keys.translation, 3, TINYGLTF_TYPE_VEC3, 0, false)});
            variantOutputs[variant].push_back({keys.node, "rotation", pack.floats(keys.rotation, 4, TINYGLTF_TYPE_VEC4, 0, false)});
            if (keys.scales) variantOutputs[variant].push_back({keys.node, "scale", pack.floats(keys.scale, 3, TINYGLTF_TYPE_VEC3, 0, false)});
          }
        } else {
          variantOutputs[variant] = detail::addCharacterChannelOutputs(pack, *c.skeleton, *c.clip, keyFrames);
        }
        if (c.scene) variantSceneOutputs[variant] = detail::addSceneChannelOutputs(pack, *c.scene, *c.clip);
      }
      const auto key = std::make_pair(c.offset_frames, length);
      auto it = timesOf.find(key);
      if (it == timesOf.end()) {
        std::vector<float> times(static_cast<std::size_t>(length));
        for (int f = 0; f < length; ++f) times[f] = static_cast<float>(static_cast<double>(c.offset_frames + f) * frameTime);
        it = timesOf.emplace(key, pack.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true)).first;
      }
      // A Biped's channels name its joints; a rig's name its file's nodes (GltfChannelOutput::joint).
      for (const detail::GltfChannelOutput& out : variantOutputs[variant]) {
        const int node = c.rig ? rigNodes[k][out.joint] : firstJoints[k] + out.joint;
        detail::addLinearChannel(anim, it->second, out.output, node, out.path);
      }
      for (const detail::GltfSceneOutput& out : variantSceneOutputs[variant]) {
        if (out.hinge >= 0) detail::addLinearChannel(anim, it->second, out.output, sceneNodes[k].hinges[out.hinge], "rotation");
        else detail::addLinearChannel(anim, it->second, out.output, sceneNodes[k].movers[out.mover], "translation");
      }
    }
    if (!anim.channels.empty()) m.animations.push_back(anim);
  }

  return detail::serialiseModel(m, fileName, o.binary);
}

void writeCrowdGltf(const std::vector<CrowdMember>& crowd, const std::string& path, const GltfWriteOptions& o) {
  const std::string target = resolveOutputPath(path);
  detail::writeGltfBytes(crowdGltfBytes(crowd, target, o), path, o.binary);
}

}  // namespace kine::formats
